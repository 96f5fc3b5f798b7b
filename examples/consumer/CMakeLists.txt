# A program that uses the installed HGPTrack package, built on its own:
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=<prefix>
# scripts/install-check.sh builds and runs it against a fresh install.
cmake_minimum_required(VERSION 3.25)
project(hgptrack_consumer LANGUAGES CXX)

find_package(HGPTrack 0.1 REQUIRED)

add_executable(track_walk main.cc)
target_link_libraries(track_walk PRIVATE HGPTrack::core)
