// Checkpoint container I/O with integrity checks, and the named-field payload.
#include "checkpoint_file.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>

#include <fcntl.h>
#include <unistd.h>

#include "atomic_file.hpp"
#include "io_error.hpp"

namespace dem2d {

namespace {

constexpr char c_magic[8] = {'D', 'E', 'M', '2', 'D', 'C', 'H', 'K'};

// The file's bytes: CheckpointError when there is no such file, IoError when the system refuses to
// read it (the file is then not judged: it may be fine).
std::vector<char> readWholeFile(const std::string& path, const char* what) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        if (errno == ENOENT) throw CheckpointError(path + ": no " + what + " (no such file)");
        throw IoError::of(path, std::string("open the ") + what);
    }
    std::vector<char> bytes;
    char buffer[1 << 16];
    while (true) {
        const ssize_t n = ::read(fd, buffer, sizeof(buffer));
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int error = errno;
            ::close(fd);
            throw IoError::of(path, std::string("read the ") + what, error);
        }
        if (n == 0) break;
        bytes.insert(bytes.end(), buffer, buffer + n);
    }
    ::close(fd);
    return bytes;
}

}  // namespace

void FieldWriter::record(std::string_view name, char code, std::size_t elementSize, std::size_t count,
                         const void* data) {
    // name length (u16), name, type code, element size (u8), count (u64), elements
    auto append = [&](const auto& v) {
        const auto* p = reinterpret_cast<const char*>(&v);
        bytes_.insert(bytes_.end(), p, p + sizeof(v));
    };
    append(static_cast<std::uint16_t>(name.size()));
    bytes_.insert(bytes_.end(), name.begin(), name.end());
    bytes_.push_back(code);
    append(static_cast<std::uint8_t>(elementSize));
    append(static_cast<std::uint64_t>(count));
    if (count > 0) {
        const auto* p = static_cast<const char*>(data);
        bytes_.insert(bytes_.end(), p, p + count * elementSize);
    }
}

FieldReader::FieldReader(std::vector<char> bytes, std::string source)
    : bytes_(std::move(bytes)), source_(std::move(source)) {
    std::size_t at = 0;
    auto take = [&](auto& v, const char* what) {
        if (bytes_.size() - at < sizeof(v)) throw CheckpointError(source_ + ": checkpoint payload ends inside a field " + what);
        std::memcpy(&v, bytes_.data() + at, sizeof(v));
        at += sizeof(v);
    };
    for (std::size_t order = 0; at < bytes_.size(); ++order) {
        std::uint16_t nameLength = 0;
        take(nameLength, "name");
        if (bytes_.size() - at < nameLength) throw CheckpointError(source_ + ": checkpoint payload ends inside a field name");
        std::string name(bytes_.data() + at, nameLength);
        at += nameLength;
        Field f{};
        std::uint8_t elementSize = 0;
        std::uint64_t count = 0;
        take(f.code, "type");
        take(elementSize, "size");
        take(count, "count");
        f.elementSize = elementSize;
        f.count = count;
        f.offset = at;
        f.order = order;
        if (elementSize == 0 || count > (bytes_.size() - at) / elementSize)
            throw CheckpointError(source_ + ": checkpoint field '" + name + "' runs past the end of the payload");
        at += count * elementSize;
        if (!fields_.emplace(name, f).second) throw CheckpointError(source_ + ": checkpoint field '" + name + "' appears twice");
    }
}

std::string FieldReader::fieldMessage(std::string_view name, const std::string& problem) const {
    return source_ + ": checkpoint field '" + std::string(name) + "' " + problem +
           " (the checkpoint was written by a build with another layout)";
}

const FieldReader::Field& FieldReader::find(std::string_view name, char code, std::size_t elementSize) {
    const auto it = fields_.find(name);
    if (it == fields_.end()) throw CheckpointError(fieldMessage(name, "is missing"));
    Field& f = it->second;
    if (f.code != code || f.elementSize != elementSize)
        throw CheckpointError(fieldMessage(name, std::string("has type '") + f.code + "' of " +
                                                     std::to_string(f.elementSize) + " bytes, expected '" + code +
                                                     "' of " + std::to_string(elementSize)));
    f.read = true;
    return f;
}

std::vector<std::string> FieldReader::namesWithPrefix(std::string_view prefix) const {
    std::vector<std::pair<std::size_t, std::string>> found;
    for (const auto& [name, f] : fields_)
        if (std::string_view(name).substr(0, prefix.size()) == prefix) found.emplace_back(f.order, name);
    std::sort(found.begin(), found.end());
    std::vector<std::string> names;
    for (auto& [order, name] : found) names.push_back(std::move(name));
    return names;
}

void FieldReader::requireAllRead() const {
    const Field* first = nullptr;
    std::string firstName;
    for (const auto& [name, f] : fields_)
        if (!f.read && (!first || f.order < first->order)) first = &f, firstName = name;
    if (first) throw CheckpointError(fieldMessage(firstName, "is unknown to this build"));
}

std::uint64_t fnv1a64(const char* data, std::size_t size) {
    std::uint64_t hash = 0xcbf29ce484222325ull;
    for (std::size_t k = 0; k < size; ++k) {
        hash ^= static_cast<unsigned char>(data[k]);
        hash *= 0x100000001b3ull;
    }
    return hash;
}

void writeCheckpointFile(const std::string& path, const FieldWriter& payload) {
    const auto& bytes = payload.bytes();
    std::string out(c_magic, sizeof(c_magic));
    auto append = [&](const auto& v) { out.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
    append(c_checkpointVersion);
    append(static_cast<std::uint64_t>(bytes.size()));
    out.append(bytes.data(), bytes.size());
    append(fnv1a64(bytes.data(), bytes.size()));
    writeFileAtomically(path, out);
}

FieldReader readCheckpointFile(const std::string& path) {
    const std::vector<char> file = readWholeFile(path, "checkpoint");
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
    return FieldReader(std::vector<char>(file.begin() + static_cast<std::ptrdiff_t>(header),
                                         file.begin() + static_cast<std::ptrdiff_t>(header + length)),
                       path);
}

}  // namespace dem2d
