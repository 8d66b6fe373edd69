// Checkpoints on the wire (dart::msg::ModelUpdate, idl/dart/model.idl): a file's bytes with
// their SHA-256, checked by every receiver before it uses them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "model.h"

namespace dart::wire {

// Lowercase hex SHA-256 of the bytes.
std::string Sha256Hex(const uint8_t* data, size_t size);
std::string Sha256Hex(const std::vector<uint8_t>& bytes);

// Throws dart::Error naming the file when it cannot be read.
std::vector<uint8_t> ReadFileBytes(const std::filesystem::path& path);

// Sets bytes and sha256 of the update from a file.
void SetModelBytes(const std::filesystem::path& file, dart::msg::ModelUpdate& update);

// Writes the update's bytes to `file` (via a temporary file, renamed) after checking their
// SHA-256 against the update's; throws dart::Error on a mismatch or a write failure.
void WriteVerifiedModel(const dart::msg::ModelUpdate& update, const std::filesystem::path& file);

}  // namespace dart::wire
