# Drivers: CAN frames and buses (drivers/can), CANopen and CiA 402, the drive emulator.
# One library per sub-folder; codecs never touch sockets, buses never know the protocol.
foreach(part can canopen cia402 hip emulator master)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
