// hss_blob.cpp — the `.hss` file (format v1; v2 = v1 + the error budget record; v3 = v2 + each block's precision,
// fp32 / fp16 / bf16; v4 = v3 + the global truncation HssOptions::globalTau; every byte in docs/hss-blob.md): writer,
// mmap loader, validation.
//
// [SECTION] byte layout constants and little-endian helpers
// [SECTION] fingerprint
// [SECTION] save
// [SECTION] load (mmap, header, sections, checksums, node table)
#include "core/hss_blob.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/confined_path.h"
#include "core/enum_names.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/finite.h"
#include "core/hss_precision.h"
#include "core/text.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the .hss format is little-endian; add byte swapping");
static_assert(sizeof(float) == 4, "float32 expected");

namespace fplay::core {

// =================================================================================================================
// [SECTION] byte layout constants and little-endian helpers
// =================================================================================================================

namespace {

constexpr char kMagic[8] = {'F', 'P', 'L', 'A', 'Y', 'H', 'S', 'S'};
constexpr std::uint32_t kVersion = 1;         // no error budget: byte-identical to earlier builds' files
constexpr std::uint32_t kVersionBudget = 2;   // version 1 + the error budget record at kBudgetAt
constexpr std::uint32_t kVersionPrecision = 3;  // + per-block precision codes in the node records (half blocks)
constexpr std::uint32_t kVersionGlobalTau = 4;  // + HssOptions::globalTau in the record's word at kGlobalTauAt
constexpr std::size_t kBudgetAt = 224;        // v2: 6 x 4-byte fields, then xxh64 of [224, 248) at 248
constexpr std::size_t kBudgetHashAt = 248;
constexpr std::size_t kGlobalTauAt = 244;     // v4: the budget record's last word (reserved 0 in v2, v3)
constexpr std::size_t kHeaderBytes = 256;     // header incl. section table and header checksum, zero padded
constexpr std::size_t kSectionTable = 88;     // offset of the section table inside the header
constexpr std::size_t kSectionEntry = 32;     // bytes per section table entry
constexpr std::size_t kHeaderHashAt = 216;    // xxh64 of header bytes [0, 216)
constexpr std::size_t kNodeRecord = 200;      // bytes per node record
constexpr std::size_t kAlign = 64;            // every section starts on a 64-byte boundary
constexpr int kSections = 4;
const char* const kSectionNames[kSections] = {"p", "q", "nodes", "arena"};
constexpr std::uint32_t kFlagBanded = 1u;     // header flags bit 0: some basis is in banded form
constexpr std::uint32_t kFlagBudget = 2u;     // v3, v4 header flags bit 1: the budget record at kBudgetAt is present
constexpr std::uint32_t kFlagGlobalTau = 4u;  // v4 header flags bit 2: globalTau at kGlobalTauAt (record checksummed)
constexpr std::uint32_t kNodeUBanded = 1u, kNodeVBanded = 2u;
// v3 node record word at +36: 4 bits per block, code = position in kPrecisionNames (0 fp32, 1 fp16, 2 bf16), in this
// order; bits 28..31 zero. Banded taus are always fp32 (not coded).
// (hss_matrix.h's nodeBlocks: the first kNodeValueBlocks)
constexpr int kPrecisionFields = kNodeValueBlocks;
template <class Node>  // HssNode or const HssNode
auto* precisionField(Node& n, int i) {
  return nodeBlocks(n)[static_cast<std::size_t>(i)];
}
std::uint32_t precisionWord(const HssNode& n) {
  std::uint32_t w = 0;
  for (int i = 0; i < kPrecisionFields; ++i)
    w |= static_cast<std::uint32_t>(precisionField(n, i)->precision) << (4 * i);
  return w;
}

std::size_t alignUp(std::size_t x) { return (x + kAlign - 1) / kAlign * kAlign; }

class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
  template <class T>
  void put(T v) {
    const std::size_t at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &v, sizeof(T));
  }
  void u32(std::uint32_t v) { put(v); }
  void i32(std::int32_t v) { put(v); }
  void u64(std::uint64_t v) { put(v); }
  void f32(float v) { put(v); }
  void block(const Block& b) {
    u64(b.offset);
    i32(b.rows);
    i32(b.cols);
  }
  void banded(const BandedBlock& b) {
    i32(b.m);
    i32(b.n);
    block(b.v);
    block(b.tau);
  }
  void padTo(std::size_t n) { out_.resize(n, 0); }

 private:
  std::vector<std::uint8_t>& out_;
};

class Reader {
 public:
  Reader(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  template <class T>
  T get() {
    FPLAY_ASSERT(at_ + sizeof(T) <= n_, "read within a size-checked record");
    T v;
    std::memcpy(&v, p_ + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::uint32_t u32() { return get<std::uint32_t>(); }
  std::int32_t i32() { return get<std::int32_t>(); }
  std::uint64_t u64() { return get<std::uint64_t>(); }
  float f32() { return get<float>(); }
  Block block() {
    Block b;
    b.offset = static_cast<std::size_t>(u64());
    b.rows = i32();
    b.cols = i32();
    return b;
  }
  BandedBlock banded() {
    BandedBlock b;
    b.m = i32();
    b.n = i32();
    b.v = block();
    b.tau = block();
    return b;
  }
  void seek(std::size_t at) { at_ = at; }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t at_ = 0;
};

std::string hex64(std::uint64_t h) {
  std::ostringstream os;
  os << "0x" << std::hex << h;
  return os.str();
}

// The header stores BandedMode and ReorderMethod as their position in the enum's name table (hss_build.h,
// reorder.h): none/all/transfer = 0/1/2, none/kl/metis = 0/1/2.
template <class E, std::size_t N>
std::uint32_t enumCode(const EnumName<E> (&table)[N], E value) {
  for (std::size_t i = 0; i < N; ++i)
    if (table[i].value == value) return static_cast<std::uint32_t>(i);
  FPLAY_ASSERT(false, "enum value missing from its name table");
  return 0;
}
/// The enum stored as `code`; an empty optional for a code outside the table.
template <class E, std::size_t N>
std::optional<E> enumFromCode(const EnumName<E> (&table)[N], std::uint32_t code) {
  if (code >= N) return std::nullopt;
  return table[code].value;
}
/// "0..2 (none, all, transfer)": the valid codes of a table, for error messages.
template <class E, std::size_t N>
std::string codeRange(const EnumName<E> (&table)[N]) {
  return "0.." + std::to_string(N - 1) + " (" + listNames(enumNames(table)) + ")";
}

}  // namespace

// =================================================================================================================
// [SECTION] fingerprint
// =================================================================================================================

RigFingerprint fingerprint(const Positions& n, const Eigen::MatrixXf& B) {
  if (B.rows() != 3 * n.rows())
    throw InvalidInput("fingerprint: B: expected " + std::to_string(3 * n.rows()) + " rows (3V, V = " +
                       std::to_string(n.rows()) + "), got " + std::to_string(B.rows()));
  RigFingerprint f;
  f.nVertices = static_cast<std::uint32_t>(n.rows());
  f.nTargets = static_cast<std::uint32_t>(B.cols());
  XXH64_state_t* st = XXH64_createState();
  if (!st) throw std::bad_alloc();
  XXH64_reset(st, 0);
  XXH64_update(st, n.data(), static_cast<std::size_t>(n.size()) * sizeof(float));
  XXH64_update(st, B.data(), static_cast<std::size_t>(B.size()) * sizeof(float));
  f.hash = XXH64_digest(st);
  XXH64_freeState(st);
  return f;
}

RigFingerprint fingerprint(const Rig& rig) { return fingerprint(rig.n, rig.B); }

// =================================================================================================================
// [SECTION] save
// =================================================================================================================

void saveHssBlob(const std::string& path, const HssMatrix& H, const HssOptions& options, const RigFingerprint& rig,
                 const ErrorBudget* budget) {
  if (budget)
    for (const auto& [name, v] : {std::pair{"relativeError", budget->relativeError},
                                  std::pair{"maxVertexError", budget->maxVertexError},
                                  std::pair{"metRelativeError", budget->metRelativeError},
                                  std::pair{"metMaxVertexError", budget->metMaxVertexError},
                                  std::pair{"mmPerMeshUnit", budget->mmPerMeshUnit}})
      if (!std::isfinite(v) || v < 0.0f)
        throw InvalidInput(path + ": error budget: " + name + ": expected a finite value >= 0, got " + describe(v));
  const bool anyBanded = H.anyBanded();
  const bool anyHalf = H.anyHalf();
  const float globalTau = options.globalTau;
  if (!std::isfinite(globalTau) || globalTau < 0.0f || globalTau >= 1.0f)
    throw InvalidInput(path + ": options.globalTau: expected a finite value in [0, 1), got " + describe(globalTau));
  const bool global = globalTau > 0.0f;
  // the oldest version that holds everything: files without the newer fields stay byte-identical to older builds'
  const std::uint32_t version = global    ? kVersionGlobalTau
                                : anyHalf ? kVersionPrecision
                                : budget  ? kVersionBudget
                                          : kVersion;
  const bool precisionWords = version >= kVersionPrecision;
  try {
    validateHssBlob(HssBlob{H, options, rig, version, std::nullopt}, anyBanded);
  } catch (const InvalidInput& e) {
    throw InvalidInput(path + ": cannot save an inconsistent HssMatrix: " + e.what());
  }
  if (static_cast<std::int64_t>(H.nRows) != 3 * static_cast<std::int64_t>(rig.nVertices) ||
      static_cast<std::int64_t>(H.nCols) != static_cast<std::int64_t>(rig.nTargets))
    throw InvalidInput(path + ": fingerprint: expected V=" + std::to_string(H.nRows / 3) + ", T=" +
                       std::to_string(H.nCols) + " (the HssMatrix's), got V=" + std::to_string(rig.nVertices) +
                       ", T=" + std::to_string(rig.nTargets));

  // Section sizes and offsets.
  std::size_t size[kSections] = {H.p.size() * 4, H.q.size() * 4, H.nodes.size() * kNodeRecord, H.arenaFloats() * 4};
  std::size_t offset[kSections];
  std::size_t at = kHeaderBytes;
  for (int s = 0; s < kSections; ++s) {
    offset[s] = alignUp(at);
    at = offset[s] + size[s];
  }
  std::vector<std::uint8_t> out;
  out.reserve(at);
  Writer w(out);
  w.padTo(kHeaderBytes);  // header is written last (it holds the section checksums)

  // p, q
  for (int s = 0; s < 2; ++s) {
    w.padTo(offset[s]);
    for (int v : s == 0 ? H.p : H.q) w.i32(v);
  }
  // node table
  w.padTo(offset[2]);
  for (const HssNode& n : H.nodes) {
    const std::size_t start = out.size();
    w.i32(n.child[0]);
    w.i32(n.child[1]);
    w.i32(n.parent);
    w.i32(n.level);
    w.i32(n.row0);
    w.i32(n.nRows);
    w.i32(n.col0);
    w.i32(n.nCols);
    w.u32((n.uBanded ? kNodeUBanded : 0u) | (n.vBanded ? kNodeVBanded : 0u));
    w.u32(precisionWords ? precisionWord(n) : 0u);  // v1 / v2: reserved 0
    w.block(n.D);
    w.block(n.U);
    w.block(n.V);
    w.block(n.B01);
    w.block(n.B10);
    w.banded(n.Ub);
    w.banded(n.Vb);
    FPLAY_ASSERT(out.size() - start == kNodeRecord, "node record layout");
  }
  // arena
  w.padTo(offset[3]);
  if (H.arenaFloats()) {
    const std::size_t a = out.size();
    out.resize(a + size[3]);
    std::memcpy(out.data() + a, H.arena(), size[3]);
  }

  // header
  std::vector<std::uint8_t> hdr;
  Writer h(hdr);
  for (char c : kMagic) h.put(c);
  h.u32(version);
  h.u32(static_cast<std::uint32_t>(kHeaderBytes));
  h.u32((anyBanded ? kFlagBanded : 0u) | (precisionWords && budget ? kFlagBudget : 0u) | (global ? kFlagGlobalTau : 0u));
  h.f32(H.tau);
  h.f32(options.tau);
  h.i32(options.levels);
  h.u32(enumCode(kBandedModeNames, options.banded));
  h.u32(enumCode(kReorderMethodNames, options.reorder.method));
  h.i32(options.reorder.levels);
  h.i32(options.reorder.maxPasses);
  h.u32(options.reorder.seed);
  h.i32(H.nRows);
  h.i32(H.nCols);
  h.u32(static_cast<std::uint32_t>(H.nodes.size()));
  h.u32(static_cast<std::uint32_t>(H.levels.size()));
  h.u32(rig.nVertices);
  h.u32(rig.nTargets);
  h.u64(rig.hash);
  h.f32(options.reorder.weightExponent);
  FPLAY_ASSERT(hdr.size() == kSectionTable, "header field layout");
  for (int s = 0; s < kSections; ++s) {
    h.u64(offset[s]);
    h.u64(size[s]);
    h.u64(XXH64(out.data() + offset[s], size[s], 0));
    h.u32(static_cast<std::uint32_t>(s));
    h.u32(0);
  }
  FPLAY_ASSERT(hdr.size() == kHeaderHashAt, "section table layout");
  h.u64(XXH64(hdr.data(), kHeaderHashAt, 0));
  h.padTo(kBudgetAt);
  if (budget || global) {
    const ErrorBudget none;  // v4 without a budget: zero fields (flag bit 1 clear)
    const ErrorBudget& b = budget ? *budget : none;
    h.f32(b.relativeError);
    h.f32(b.maxVertexError);
    h.f32(b.metRelativeError);
    h.f32(b.metMaxVertexError);
    h.f32(b.mmPerMeshUnit);
    FPLAY_ASSERT(hdr.size() == kGlobalTauAt, "global tau layout");
    h.f32(globalTau);  // v2, v3: reserved 0
    FPLAY_ASSERT(hdr.size() == kBudgetHashAt, "budget record layout");
    h.u64(XXH64(hdr.data() + kBudgetAt, kBudgetHashAt - kBudgetAt, 0));
  }
  h.padTo(kHeaderBytes);
  std::memcpy(out.data(), hdr.data(), kHeaderBytes);
  writeFileAtomic(path, out);
}

// =================================================================================================================
// [SECTION] load
// =================================================================================================================

namespace {

/// The bytes a blob is read from: a read-only mapping of the file, or a 64-byte aligned copy of bytes in memory.
struct BlobBytes {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

std::shared_ptr<const BlobBytes> mapFile(const std::string& path) {
  // O_NONBLOCK: a FIFO named as a blob cannot hang the open; fstat then refuses anything but a regular file
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw FileError(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    throw FileError(path + ": cannot stat: " + std::strerror(e));
  }
  if (S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw FileError(path + ": is a directory, expected a .hss file");
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw FileError(path + ": is a " + fileTypeName(st.st_mode) + ", expected a .hss file");
  }
  const std::size_t size = static_cast<std::size_t>(st.st_size);
  if (size < kHeaderBytes) {
    ::close(fd);
    throw FileError(path + ": truncated: expected at least " + std::to_string(kHeaderBytes) +
                    " bytes (the header), got " + std::to_string(size));
  }
  void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  const int e = errno;
  ::close(fd);
  if (p == MAP_FAILED) throw FileError(path + ": cannot mmap: " + std::strerror(e));
  auto* m = new BlobBytes{static_cast<const std::uint8_t*>(p), size};
  return std::shared_ptr<const BlobBytes>(m, [](const BlobBytes* mm) {
    ::munmap(const_cast<std::uint8_t*>(mm->data), mm->size);
    delete mm;
  });
}

/// The record at kBudgetAt (docs/hss-blob.md): its checksum; the word at kGlobalTauAt zero unless `globalTau`
/// (version 4, flag bit 2: then HssOptions::globalTau, finite in (0, 1)); with `budget` (version 2, or flag bit 1)
/// every budget field finite and >= 0, else all of them 0. `fail` builds the FileError naming the file.
template <class Fail>
void readBudgetRecord(const std::uint8_t* header, bool budget, bool globalTau, HssBlob& blob, const Fail& fail) {
  Reader r(header, kHeaderBytes);
  r.seek(kBudgetHashAt);
  if (r.u64() != XXH64(header + kBudgetAt, kBudgetHashAt - kBudgetAt, 0))
    throw fail("checksum mismatch in section budget");
  r.seek(kBudgetAt);
  ErrorBudget b;
  b.relativeError = r.f32();
  b.maxVertexError = r.f32();
  b.metRelativeError = r.f32();
  b.metMaxVertexError = r.f32();
  b.mmPerMeshUnit = r.f32();
  if (globalTau) {
    const float g = r.f32();
    if (!std::isfinite(g) || g <= 0.0f || g >= 1.0f)  // isfinite first: no NaN compare (FP traps in Debug tests)
      throw fail("header: global tau: expected a finite value in (0, 1), got " + describe(g));
    blob.options.globalTau = g;
  } else if (const std::uint32_t reserved = r.u32(); reserved != 0) {
    throw fail("budget: reserved: expected 0, got " + std::to_string(reserved));
  }
  if (!budget) {
    for (std::size_t i = kBudgetAt; i < kGlobalTauAt; ++i)  // by bytes: no float compare of what may be a NaN
      if (header[i] != 0) throw fail("budget: expected zero fields without header flag bit 1 (no budget recorded)");
    return;
  }
  for (const auto& [name, v] : {std::pair{"relative error", b.relativeError},
                                std::pair{"max vertex error", b.maxVertexError},
                                std::pair{"met relative error", b.metRelativeError},
                                std::pair{"met max vertex error", b.metMaxVertexError},
                                std::pair{"mm per mesh unit", b.mmPerMeshUnit}})
    if (!std::isfinite(v) || v < 0.0f)  // isfinite first: no NaN compare (FP traps in Debug tests)
      throw fail("budget: " + std::string(name) + ": expected a finite value >= 0, got " + describe(v));
  blob.budget = b;
}


std::shared_ptr<const BlobBytes> copyBytes(const std::uint8_t* data, std::size_t size, const std::string& where) {
  if (size < kHeaderBytes)
    throw FileError(where + ": truncated: expected at least " + std::to_string(kHeaderBytes) +
                    " bytes (the header), got " + std::to_string(size));
  // aligned like a mapping (the arena starts on a 64-byte boundary of the file)
  auto storage = std::shared_ptr<std::uint8_t>(static_cast<std::uint8_t*>(::operator new(size, std::align_val_t(kAlign))),
                                               [](std::uint8_t* q) { ::operator delete(q, std::align_val_t(kAlign)); });
  std::memcpy(storage.get(), data, size);
  auto* m = new BlobBytes{storage.get(), size};
  return std::shared_ptr<const BlobBytes>(m, [storage](const BlobBytes* mm) { delete mm; });
}

/// Decodes and validates a blob whose bytes `bytes` keeps alive (the arena points into them). Everything a count
/// in the file sizes is checked against the file's size before it is allocated.
HssBlob parseBlob(const std::shared_ptr<const BlobBytes>& bytes, const std::string& path) {
  const std::uint8_t* base = bytes->data;
  const std::size_t fileSize = bytes->size;
  auto fail = [&](const std::string& what) { return FileError(path + ": " + what); };

  if (std::memcmp(base, kMagic, 8) != 0) throw fail("bad magic: expected \"FPLAYHSS\" (not a .hss file)");
  Reader r(base, kHeaderBytes);
  r.seek(8);
  const std::uint32_t version = r.u32();
  if (version < kVersion || version > kVersionGlobalTau)
    throw fail("unsupported version " + std::to_string(version) + " (this build reads versions " +
               std::to_string(kVersion) + " to " + std::to_string(kVersionGlobalTau) + ")");
  {
    Reader hr(base, kHeaderBytes);
    hr.seek(kHeaderHashAt);
    if (hr.u64() != XXH64(base, kHeaderHashAt, 0)) throw fail("checksum mismatch in section header");
  }
  const std::uint32_t headerBytes = r.u32();
  if (headerBytes != kHeaderBytes)
    throw fail("header: expected " + std::to_string(kHeaderBytes) + " header bytes, got " + std::to_string(headerBytes));
  const std::uint32_t flags = r.u32();
  HssBlob blob;
  blob.version = version;
  const bool hasBudget = version == kVersionBudget || (version >= kVersionPrecision && (flags & kFlagBudget));
  const bool hasGlobalTau = version >= kVersionGlobalTau && (flags & kFlagGlobalTau);
  if (hasBudget || hasGlobalTau) readBudgetRecord(base, hasBudget, hasGlobalTau, blob, fail);
  blob.H.tau = r.f32();
  blob.options.tau = r.f32();
  blob.options.levels = r.i32();
  const std::uint32_t banded = r.u32(), method = r.u32();
  const std::optional<BandedMode> bandedMode = enumFromCode(kBandedModeNames, banded);
  const std::optional<ReorderMethod> reorderMethod = enumFromCode(kReorderMethodNames, method);
  if (!bandedMode)
    throw fail("header: banded mode: expected " + codeRange(kBandedModeNames) + ", got " + std::to_string(banded));
  if (!reorderMethod)
    throw fail("header: reorder method: expected " + codeRange(kReorderMethodNames) + ", got " + std::to_string(method));
  blob.options.banded = *bandedMode;
  blob.options.reorder.method = *reorderMethod;
  blob.options.reorder.levels = r.i32();
  blob.options.reorder.maxPasses = r.i32();
  blob.options.reorder.seed = r.u32();
  blob.H.nRows = r.i32();
  blob.H.nCols = r.i32();
  const std::uint32_t nNodes = r.u32(), nLevels = r.u32();
  blob.rig.nVertices = r.u32();
  blob.rig.nTargets = r.u32();
  blob.rig.hash = r.u64();
  blob.options.reorder.weightExponent = r.f32();
  const float e = blob.options.reorder.weightExponent;
  if (!std::isfinite(e) || e <= 0.0f || e > 4.0f)  // isfinite first: no NaN compare (FP traps in Debug tests)
    throw fail("header: reorder weightExponent: expected (0, 4], got " + describe(e));
  for (const auto& [name, t] : {std::pair<const char*, float>{"HssMatrix::tau", blob.H.tau}, {"options tau", blob.options.tau}})
    if (!std::isfinite(t) || t < 0.0f) throw fail(std::string("header: ") + name + ": expected a finite tau >= 0, got " + describe(t));
  if (blob.H.nRows < 0 || blob.H.nCols < 0 || blob.H.nRows % 3 != 0)
    throw fail("header: matrix size: expected 3V x T, got " + std::to_string(blob.H.nRows) + " x " +
               std::to_string(blob.H.nCols));
  if (static_cast<std::int64_t>(blob.H.nRows) != 3 * static_cast<std::int64_t>(blob.rig.nVertices) ||
      static_cast<std::uint32_t>(blob.H.nCols) != blob.rig.nTargets)
    throw fail("header: fingerprint V=" + std::to_string(blob.rig.nVertices) + ", T=" +
               std::to_string(blob.rig.nTargets) + " does not match the matrix size " + std::to_string(blob.H.nRows) +
               " x " + std::to_string(blob.H.nCols));
  // the level count sizes H.levels: bound it before anything is allocated (a tree of N nodes has at most N levels)
  if (nNodes < 1 || nLevels < 1 || nLevels > nNodes || nLevels > static_cast<std::uint32_t>(kMaxHssLevels))
    throw fail("header: " + std::to_string(nNodes) + " nodes in " + std::to_string(nLevels) + " levels: expected >= 1 node in 1.." +
               std::to_string(kMaxHssLevels) + " levels, no more levels than nodes");

  // Section table.
  const std::uint64_t expectSize[kSections] = {static_cast<std::uint64_t>(blob.H.nRows / 3) * 4,
                                               static_cast<std::uint64_t>(blob.H.nCols) * 4,
                                               static_cast<std::uint64_t>(nNodes) * kNodeRecord, 0};
  std::uint64_t off[kSections], sz[kSections], sum[kSections];
  r.seek(kSectionTable);
  std::uint64_t prevEnd = kHeaderBytes;
  for (int s = 0; s < kSections; ++s) {
    off[s] = r.u64();
    sz[s] = r.u64();
    sum[s] = r.u64();
    const std::uint32_t id = r.u32();
    r.u32();
    const std::string name = std::string("section ") + kSectionNames[s];
    if (id != static_cast<std::uint32_t>(s))
      throw fail(name + ": expected id " + std::to_string(s) + ", got " + std::to_string(id));
    if (off[s] % kAlign != 0 || off[s] < prevEnd || off[s] > (std::uint64_t(1) << 62) || sz[s] > (std::uint64_t(1) << 62))
      throw fail(name + ": bad offset " + std::to_string(off[s]) + " (expected 64-byte aligned, after byte " +
                 std::to_string(prevEnd) + ")");
    if (s < 3 && sz[s] != expectSize[s])
      throw fail(name + ": expected " + std::to_string(expectSize[s]) + " bytes, got " + std::to_string(sz[s]));
    if (s == 3 && sz[s] % 4 != 0)
      throw fail(name + ": expected a multiple of 4 bytes (float32), got " + std::to_string(sz[s]));
    prevEnd = off[s] + sz[s];
  }
  if (fileSize < prevEnd)
    throw fail("truncated: expected " + std::to_string(prevEnd) + " bytes, got " + std::to_string(fileSize));
  if (fileSize > prevEnd)
    throw fail("trailing data: expected " + std::to_string(prevEnd) + " bytes, got " + std::to_string(fileSize));
  for (int s = 0; s < kSections; ++s)
    if (XXH64(base + off[s], static_cast<std::size_t>(sz[s]), 0) != sum[s])
      throw fail(std::string("checksum mismatch in section ") + kSectionNames[s]);
  const std::uint32_t knownFlags = version >= kVersionGlobalTau   ? (kFlagBanded | kFlagBudget | kFlagGlobalTau)
                                  : version >= kVersionPrecision ? (kFlagBanded | kFlagBudget)
                                                                 : kFlagBanded;
  if (flags & ~knownFlags) throw fail("header: unknown flags " + std::to_string(flags));

  // Everything below is sized by sections that lie inside the file.
  for (int s = 0; s < 2; ++s) {
    std::vector<int>& v = s == 0 ? blob.H.p : blob.H.q;
    v.resize(static_cast<std::size_t>(sz[s] / 4));
    if (!v.empty()) std::memcpy(v.data(), base + off[s], static_cast<std::size_t>(sz[s]));
  }
  blob.H.nodes.resize(nNodes);
  Reader nr(base + off[2], static_cast<std::size_t>(sz[2]));
  for (std::uint32_t k = 0; k < nNodes; ++k) {
    HssNode& n = blob.H.nodes[k];
    n.child[0] = nr.i32();
    n.child[1] = nr.i32();
    n.parent = nr.i32();
    n.level = nr.i32();
    n.row0 = nr.i32();
    n.nRows = nr.i32();
    n.col0 = nr.i32();
    n.nCols = nr.i32();
    const std::uint32_t nf = nr.u32();
    const std::uint32_t reserved = nr.u32();  // v3: the precision word
    if (nf & ~(kNodeUBanded | kNodeVBanded))
      throw fail("inconsistent node table: node " + std::to_string(k) + ": unknown flags " + std::to_string(nf));
    if (reserved != 0 && version < kVersionPrecision)
      throw fail("inconsistent node table: node " + std::to_string(k) + ": reserved field " + std::to_string(reserved) +
                 ", expected 0");
    n.uBanded = nf & kNodeUBanded;
    n.vBanded = nf & kNodeVBanded;
    n.D = nr.block();
    n.U = nr.block();
    n.V = nr.block();
    n.B01 = nr.block();
    n.B10 = nr.block();
    n.Ub = nr.banded();
    n.Vb = nr.banded();
    if (reserved >> (4 * kPrecisionFields))
      throw fail("section nodes: node " + std::to_string(k) + ": precision word " + hex64(reserved) +
                 ": expected bits 28..31 zero");
    for (int i = 0; i < kPrecisionFields; ++i) {
      const std::uint32_t code = (reserved >> (4 * i)) & 0xfu;
      const std::optional<Precision> p = enumFromCode(kPrecisionNames, code);
      if (!p)
        throw fail("section nodes: node " + std::to_string(k) + ": " + kNodeBlockNames[i] + " precision: expected " +
                   codeRange(kPrecisionNames) + ", got " + std::to_string(code));
      precisionField(n, i)->precision = *p;
    }
    if (n.level < 0 || static_cast<std::uint32_t>(n.level) >= nLevels)  // indexes H.levels just below
      throw fail("inconsistent node table: node " + std::to_string(k) + ": level " + std::to_string(n.level) +
                 " outside 0.." + std::to_string(static_cast<int>(nLevels) - 1));
  }
  blob.H.levels.assign(nLevels, {});
  for (std::uint32_t k = 0; k < nNodes; ++k)
    blob.H.levels[static_cast<std::size_t>(blob.H.nodes[k].level)].push_back(static_cast<int>(k));
  // arena: used in place (the bytes stay alive as long as the HssMatrix or a copy of it)
  const float* arena = reinterpret_cast<const float*>(base + off[3]);
  blob.H.adoptArena(std::shared_ptr<const void>(bytes, bytes.get()), arena, static_cast<std::size_t>(sz[3] / 4));
  if (blob.H.anyHalf()) blob.options.precision = storedPrecision(blob.H);
  try {
    validateHssBlob(blob, (flags & kFlagBanded) != 0);
  } catch (const InvalidInput& ex) {
    throw fail(ex.what());
  }
  return blob;
}

}  // namespace

void validateHssBlob(const HssBlob& blob, bool headerBanded) {
  const HssMatrix& H = blob.H;
  try {
    H.validate();
  } catch (const InvalidInput& e) {
    throw InvalidInput(std::string("inconsistent node table: ") + e.what());
  }
  if (H.anyBanded() != headerBanded)
    throw InvalidInput(std::string("inconsistent node table: header banded flag (") + (headerBanded ? "1" : "0") +
                       ") does not match the nodes (" + (H.anyBanded() ? "some" : "no") + " banded basis)");
  // every value the sweeps can read is finite (NaN / inf would come out of every matvec)
  if (!H.anyHalf()) {
    if (!allFinite(H.arena(), H.arenaFloats()))
      for (std::size_t i = 0; i < H.arenaFloats(); ++i)
        if (!allFinite(H.arena() + i, 1))
          throw InvalidInput("arena: expected finite values, got " + describe(H.arena()[i]) + " at float " +
                             std::to_string(i));
    return;
  }
  // v3: block by block in its own precision (validate() has put every block inside the arena)
  for (std::size_t k = 0; k < H.nodes.size(); ++k) {
    const HssNode& n = H.nodes[k];
    const auto blocks = nodeBlocks(n);
    for (int bi = 0; bi < kNodeBlocks; ++bi) {
      const char* name = kNodeBlockNames[bi];
      const Block* b = blocks[static_cast<std::size_t>(bi)];
      const std::string where = "arena: node " + std::to_string(k) + " " + name + " (" +
                                enumName(kPrecisionNames, b->precision) + ", floats [" + std::to_string(b->offset) +
                                ", +" + std::to_string(b->words()) + "))";
      const float* f = H.arena() + b->offset;
      if (b->precision == Precision::F32) {
        if (!allFinite(f, b->size()))
          for (std::size_t i = 0; i < b->size(); ++i)
            if (!allFinite(f + i, 1))
              throw InvalidInput(where + ": expected finite values, got " + describe(f[i]) + " at value " + std::to_string(i));
        continue;
      }
      const unsigned char* h = reinterpret_cast<const unsigned char*>(f);
      for (std::size_t i = 0; i < 2 * b->words(); ++i) {
        const std::uint16_t v = static_cast<std::uint16_t>(h[2 * i] | h[2 * i + 1] << 8);
        if (i >= b->size() && v != 0)
          throw InvalidInput(where + ": padding after value " + std::to_string(b->size()) + ": expected 0, got " +
                             hex64(v));
        if (i < b->size() && !halfIsFinite(b->precision, v))
          throw InvalidInput(where + ": expected finite values, got " + hex64(v) + " at value " + std::to_string(i));
      }
    }
  }
}

HssBlob loadHssBlob(const std::string& path) { return parseBlob(mapFile(path), path); }

HssBlob loadHssBlobFromMemory(const std::uint8_t* data, std::size_t size, const std::string& where) {
  return parseBlob(copyBytes(data, size, where), where);
}

HssBlob loadHssBlobFor(const std::string& path, const Rig& rig) {
  HssBlob blob = loadHssBlob(path);
  const RigFingerprint f = fingerprint(rig);
  if (f != blob.rig)
    throw FileError(path + ": made for another rig: blob has V=" + std::to_string(blob.rig.nVertices) + ", T=" +
                    std::to_string(blob.rig.nTargets) + ", hash=" + hex64(blob.rig.hash) + "; rig has V=" +
                    std::to_string(f.nVertices) + ", T=" + std::to_string(f.nTargets) + ", hash=" + hex64(f.hash));
  return blob;
}

}  // namespace fplay::core
