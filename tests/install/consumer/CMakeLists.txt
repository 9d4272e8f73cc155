# A project outside concerto's tree that uses it only through find_package(concerto): one
# program per exported target group, each linked to that target alone, so each target's
# usage requirements (include directories, dependencies) are proven on their own.
cmake_minimum_required(VERSION 3.22)
project(concerto_consumer LANGUAGES CXX)
find_package(concerto 0.1 REQUIRED)
include(concerto_programs.cmake)
