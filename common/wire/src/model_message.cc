#include "dart/wire/model_message.h"

#include <fmt/format.h>
#include <openssl/evp.h>

#include <fstream>
#include <memory>

#include "dart/core/error.h"

namespace dart::wire {

std::string Sha256Hex(const uint8_t* data, size_t size) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(data, size, digest, &length, EVP_sha256(), nullptr) != 1) {
    Fail("sha256: OpenSSL failed to hash {} bytes", size);
  }
  std::string hex;
  hex.reserve(2 * length);
  for (unsigned int i = 0; i < length; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

std::string Sha256Hex(const std::vector<uint8_t>& bytes) {
  return Sha256Hex(bytes.data(), bytes.size());
}

std::vector<uint8_t> ReadFileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail("{}: cannot read", path.string());
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  if (in.bad()) Fail("{}: read error", path.string());
  return bytes;
}

void SetModelBytes(const std::filesystem::path& file, dart::msg::ModelUpdate& update) {
  update.bytes(ReadFileBytes(file));
  update.sha256(Sha256Hex(update.bytes()));
}

void WriteVerifiedModel(const dart::msg::ModelUpdate& update, const std::filesystem::path& file) {
  const std::string got = Sha256Hex(update.bytes());
  const std::string want = update.sha256().to_string();
  if (got != want) {
    Fail("model update {} ({} bytes): sha256 {} does not match the announced {}", update.version(),
         update.bytes().size(), got, want);
  }
  std::filesystem::create_directories(file.parent_path());
  const std::filesystem::path tmp = file.string() + ".part";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) Fail("{}: cannot write", tmp.string());
    out.write(reinterpret_cast<const char*>(update.bytes().data()),
              static_cast<std::streamsize>(update.bytes().size()));
    if (!out) Fail("{}: write error", tmp.string());
  }
  std::filesystem::rename(tmp, file);
}

}  // namespace dart::wire
