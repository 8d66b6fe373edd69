// The IPv4 address of a host name or address (discovery.cc), shared by the Discovery Server and
// the initial peers settings. Private to dart::dds.
#pragma once

#include <string>
#include <string_view>

namespace dart::dds::detail {

// `host` itself when it is an IPv4 address, else its first IPv4 address. Throws dart::Error
// naming `what` (e.g. "Discovery Server host") when it does not resolve.
std::string ResolveIPv4(const std::string& host, std::string_view what);

// Letters, digits, '-', '.', '_', at most 253 characters.
bool ValidHostName(std::string_view host);

}  // namespace dart::dds::detail
