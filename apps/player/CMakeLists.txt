# odamot-player (./odamot player): publishes a sequence, a video or a recorded
# LCM log of images on IMAGE, at real rate, in lockstep or windowed.
add_library(odamot_player STATIC image_feed.cpp player.cpp)
target_include_directories(odamot_player PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(odamot_player PUBLIC odamot::transport odamot::io odamot::node_support)
odamot_target_defaults(odamot_player)
odamot_add_app(odamot-player SOURCES main.cpp LIBS odamot_player)
