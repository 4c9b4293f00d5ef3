# A downstream project, as a user would write it. Built by the consumer_find_package test.
cmake_minimum_required(VERSION 3.25)
project(rcubic_consumer LANGUAGES CXX)
find_package(rcubic 0.1 CONFIG REQUIRED COMPONENTS cvode)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rcubic::rcubic rcubic::cvode)
