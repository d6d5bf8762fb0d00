# Drivers: CAN frames and buses (drivers/can), CANopen and CiA 402, the hip robot's clock, the drive
# emulator and the master. One library per sub-folder; codecs never touch sockets, buses never know the
# protocol.
foreach(part can canopen cia402 hip emulator master)
  add_subdirectory(${part})
endforeach()
