// Checkpoint container I/O with integrity checks.
#include "checkpoint_file.hpp"

#include <fstream>
#include <iterator>

#include "atomic_file.hpp"

namespace dem2d {

namespace {
constexpr char c_magic[8] = {'D', 'E', 'M', '2', 'D', 'C', 'H', 'K'};
}

std::uint64_t fnv1a64(const char* data, std::size_t size) {
    std::uint64_t hash = 0xcbf29ce484222325ull;
    for (std::size_t k = 0; k < size; ++k) {
        hash ^= static_cast<unsigned char>(data[k]);
        hash *= 0x100000001b3ull;
    }
    return hash;
}

void writeCheckpointFile(const std::string& path, const PayloadWriter& payload) {
    const auto& bytes = payload.bytes();
    std::string out(c_magic, sizeof(c_magic));
    auto append = [&](const auto& v) { out.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
    append(c_checkpointVersion);
    append(static_cast<std::uint64_t>(bytes.size()));
    out.append(bytes.data(), bytes.size());
    append(fnv1a64(bytes.data(), bytes.size()));
    writeFileAtomically(path, out);
}

PayloadReader readCheckpointFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw CheckpointError(path + ": cannot open the checkpoint");
    const std::vector<char> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t header = sizeof(c_magic) + sizeof(std::uint32_t) + sizeof(std::uint64_t);
    if (file.size() < header || std::memcmp(file.data(), c_magic, sizeof(c_magic)) != 0)
        throw CheckpointError(path + ": not a dem2d checkpoint");
    std::uint32_t version = 0;
    std::uint64_t length = 0;
    std::memcpy(&version, file.data() + sizeof(c_magic), sizeof(version));
    std::memcpy(&length, file.data() + sizeof(c_magic) + sizeof(version), sizeof(length));
    if (version != c_checkpointVersion)
        throw CheckpointError(path + ": checkpoint format version " + std::to_string(version) + ", this build reads " +
                              std::to_string(c_checkpointVersion));
    if (file.size() != header + length + sizeof(std::uint64_t))
        throw CheckpointError(path + ": checkpoint is truncated or padded (" + std::to_string(file.size()) +
                              " bytes, expected " + std::to_string(header + length + sizeof(std::uint64_t)) + ")");
    std::uint64_t stored = 0;
    std::memcpy(&stored, file.data() + header + length, sizeof(stored));
    if (fnv1a64(file.data() + header, length) != stored)
        throw CheckpointError(path + ": checkpoint checksum mismatch (the file is corrupted)");
    return PayloadReader(std::vector<char>(file.begin() + static_cast<std::ptrdiff_t>(header),
                                           file.begin() + static_cast<std::ptrdiff_t>(header + length)));
}

}  // namespace dem2d
