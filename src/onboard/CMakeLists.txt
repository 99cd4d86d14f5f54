# onboard: the executive served over the link, with the robot's own library of documents and
# compiled behaviors.
add_library(tandem_onboard onboard.cpp)
add_library(Tandem::onboard ALIAS tandem_onboard)
target_link_libraries(tandem_onboard PUBLIC tandem_engine tandem_link tandem_model PRIVATE tandem_codegen)
