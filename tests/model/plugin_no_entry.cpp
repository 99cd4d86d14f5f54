// A broken test plugin: a shared library without the entry point (no TANDEM_PLUGIN).
extern "C" __attribute__((visibility("default"))) int tandem_plugin_version() {
  return 1;
}
