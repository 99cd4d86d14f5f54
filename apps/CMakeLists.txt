add_subdirectory(tandem)
