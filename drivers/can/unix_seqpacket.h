#pragma once
// UNIX-domain SOCK_SEQPACKET sockets, the transport of the virtual hub: reliable, ordered, and each
// send() is one packet (one CAN frame, one control command) on the other side.

#include <sys/un.h>

#include <string>

#include <legbench/drivers/can/file_descriptor.h>

namespace legbench::can {

// The address of a socket file; BusError if `path` is empty or longer than sun_path allows (107
// characters). `owner` starts the message, e.g. "virtual:/tmp/x.sock".
sockaddr_un unix_socket_address(const std::string& path, const std::string& owner);

// A connected, non-blocking, close-on-exec socket; on failure an invalid descriptor and
// `error_number` = errno.
FileDescriptor connect_seqpacket(const sockaddr_un& address, int& error_number);

// A listening, non-blocking socket at `path`. A socket file left behind by a hub that died (nobody
// accepts on it) is replaced; a live one is a BusError, as is any other failure.
FileDescriptor listen_seqpacket(const std::string& path, const std::string& owner);

}  // namespace legbench::can
