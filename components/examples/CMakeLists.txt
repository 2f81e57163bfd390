# Example components to copy when writing your own (like ROS 2's talker/listener).
tabv_add_component(tabv_example_talker SOURCES talker/component.cpp)
tabv_add_component(tabv_example_listener SOURCES listener/component.cpp)
