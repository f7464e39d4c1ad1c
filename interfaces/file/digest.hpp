// Content digests of the files a run depends on (the parameters, the scenario), so that a
// recording or a report can say which ones it ran with. OpenSSL's SHA-256.
#pragma once

#include <string>
#include <string_view>

namespace hil::file {

/// The SHA-256 of `bytes`, as 64 lowercase hex digits.
std::string Sha256Hex(std::string_view bytes);

/// The whole content of `path`; throws std::runtime_error naming the path and the reason if it
/// cannot be read.
std::string ReadWholeFile(const std::string& path);

}  // namespace hil::file
