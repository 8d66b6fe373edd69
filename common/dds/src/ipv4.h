// Host names and addresses in the lists of the Discovery Server and initial peers settings
// (defined in discovery.cc). Private to dart::dds.
#pragma once

#include <string>
#include <string_view>

namespace dart::dds::detail {

// `host` itself when it is an IPv4 address, else its first IPv4 address. Throws dart::Error
// naming `what` (e.g. "Discovery Server host") when it does not resolve.
std::string ResolveIPv4(const std::string& host, std::string_view what);

// Letters, digits, '-', '.', '_', at most 253 characters.
bool ValidHostName(std::string_view host);

// `s` without leading and trailing white space.
std::string_view Trim(std::string_view s);

}  // namespace dart::dds::detail
