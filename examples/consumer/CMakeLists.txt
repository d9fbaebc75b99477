# Out-of-tree consumer: proves that an installed raycontact works through find_package, and, when
# the install has the CUDA component, that find_package(raycontact COMPONENTS cuda) links it, and
# with the Simbody component, that find_package(raycontact COMPONENTS simbody) does, and with the
# MuJoCo component, find_package(raycontact COMPONENTS mujoco).
cmake_minimum_required(VERSION 3.20)
project(raycontact_consumer LANGUAGES CXX)
find_package(raycontact 0.13 REQUIRED OPTIONAL_COMPONENTS cuda simbody mujoco)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE raycontact::raycontact)
if(raycontact_cuda_FOUND)
  # Host-only header: a plain C++ program links the GPU back end without compiling CUDA.
  find_package(raycontact 0.13 REQUIRED COMPONENTS cuda)
  add_executable(consumer_cuda main_cuda.cpp)
  target_link_libraries(consumer_cuda PRIVATE raycontact::cuda)
endif()
if(raycontact_simbody_FOUND)
  find_package(raycontact 0.13 REQUIRED COMPONENTS simbody)
  add_executable(consumer_simbody main_simbody.cpp)
  target_link_libraries(consumer_simbody PRIVATE raycontact::simbody)
endif()
if(raycontact_mujoco_FOUND)
  find_package(raycontact 0.13 REQUIRED COMPONENTS mujoco)
  add_executable(consumer_mujoco main_mujoco.cpp)
  target_link_libraries(consumer_mujoco PRIVATE raycontact::mujoco)
endif()
