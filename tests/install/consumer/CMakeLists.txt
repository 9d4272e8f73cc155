# A project outside concerto's tree that uses it only through find_package(concerto).
cmake_minimum_required(VERSION 3.22)
project(concerto_consumer LANGUAGES CXX)
find_package(concerto 0.1 REQUIRED)
add_executable(concerto_consumer main.cpp)
target_link_libraries(concerto_consumer PRIVATE concerto::concerto)
