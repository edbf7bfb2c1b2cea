// hss_blob_test.cpp — the .hss file (core/hss_blob.h, docs/hss-blob.md): round trip of a hand-built HssMatrix
// with dense and banded bases, deterministic bytes, in-place (mmap) arena, and every refusal path.
#include <catch2/catch.hpp>
#include <xxhash.h>

#include <Eigen/QR>
#include <cmath>
#include <cstring>
#include <limits>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "core/banded_householder.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/hss_blob.h"
#include "core/hss_matvec.h"
#include "core/hss_precision.h"
#include "test_paths.h"

using namespace fplay;

namespace {

Eigen::MatrixXf randomMatrix(int r, int c, std::mt19937& rng) {
  std::normal_distribution<float> N(0.0f, 1.0f);
  Eigen::MatrixXf A(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) A(i, j) = N(rng);
  return A;
}
Eigen::MatrixXf orthonormal(int m, int n, std::mt19937& rng) {
  Eigen::HouseholderQR<Eigen::MatrixXf> qr(randomMatrix(m, n, rng));
  return qr.householderQ() * Eigen::MatrixXf::Identity(m, n);
}

// A two-level H for V = 16 vertices, T = 8 targets: root 0, inner 1 and 2, leaves 3..6 (12 rows x 2 columns).
// Leaf ranks ku = 2, kv = 1. Banded bases: leaf 3 U, leaf 4 V, inner 1 V, inner 2 U.
core::HssMatrix makeH(unsigned seed) {
  std::mt19937 rng(seed);
  core::HssMatrix H;
  H.nRows = 48;
  H.nCols = 8;
  H.tau = 1e-3f;
  H.p.resize(16);
  H.q.resize(8);
  for (int i = 0; i < 16; ++i) H.p[static_cast<std::size_t>(i)] = i;
  for (int j = 0; j < 8; ++j) H.q[static_cast<std::size_t>(j)] = j;
  std::shuffle(H.p.begin(), H.p.end(), rng);
  std::shuffle(H.q.begin(), H.q.end(), rng);
  H.nodes.resize(7);
  H.levels = {{0}, {1, 2}, {3, 4, 5, 6}};
  auto& N = H.nodes;
  N[0].child[0] = 1, N[0].child[1] = 2, N[0].nRows = 48, N[0].nCols = 8;
  for (int k = 1; k <= 2; ++k) {
    N[static_cast<std::size_t>(k)].child[0] = 2 * k + 1, N[static_cast<std::size_t>(k)].child[1] = 2 * k + 2;
    N[static_cast<std::size_t>(k)].parent = 0, N[static_cast<std::size_t>(k)].level = 1;
    N[static_cast<std::size_t>(k)].row0 = (k - 1) * 24, N[static_cast<std::size_t>(k)].nRows = 24;
    N[static_cast<std::size_t>(k)].col0 = (k - 1) * 4, N[static_cast<std::size_t>(k)].nCols = 4;
  }
  for (int k = 3; k <= 6; ++k) {
    core::HssNode& n = N[static_cast<std::size_t>(k)];
    n.parent = (k - 1) / 2, n.level = 2;
    n.row0 = (k - 3) * 12, n.nRows = 12, n.col0 = (k - 3) * 2, n.nCols = 2;
    n.D = H.append(randomMatrix(12, 2, rng));
    if (k == 3) {
      n.uBanded = true;
      n.Ub = core::appendBanded(H, core::bandedHouseholder(orthonormal(12, 2, rng)));
    } else {
      n.U = H.append(orthonormal(12, 2, rng));
    }
    if (k == 4) {
      n.vBanded = true;
      n.Vb = core::appendBanded(H, core::bandedHouseholder(orthonormal(2, 1, rng)));
    } else {
      n.V = H.append(orthonormal(2, 1, rng));
    }
  }
  for (int k = 1; k <= 2; ++k) {
    core::HssNode& n = N[static_cast<std::size_t>(k)];
    n.B01 = H.append(randomMatrix(2, 1, rng));
    n.B10 = H.append(randomMatrix(2, 1, rng));
    if (k == 2) {
      n.uBanded = true;
      n.Ub = core::appendBanded(H, core::bandedHouseholder(orthonormal(4, 2, rng)));
    } else {
      n.U = H.append(orthonormal(4, 2, rng));
    }
    if (k == 1) {
      n.vBanded = true;
      n.Vb = core::appendBanded(H, core::bandedHouseholder(orthonormal(2, 1, rng)));
    } else {
      n.V = H.append(orthonormal(2, 1, rng));
    }
  }
  N[0].B01 = H.append(randomMatrix(2, 1, rng));
  N[0].B10 = H.append(randomMatrix(2, 1, rng));
  H.validate();
  return H;
}

core::Rig makeRig(unsigned seed) {
  std::mt19937 rng(seed);
  core::Rig rig;
  rig.n = randomMatrix(16, 3, rng);
  rig.B = randomMatrix(48, 8, rng);
  return rig;
}

core::HssOptions makeOptions() {
  core::HssOptions o;
  o.tau = 1e-3f;
  o.levels = 2;
  o.banded = core::BandedMode::All;
  o.reorder.method = core::ReorderMethod::Metis;
  o.reorder.levels = 2;
  o.reorder.maxPasses = 5;
  o.reorder.seed = 77;
  o.reorder.weightExponent = 0.5f;
  return o;
}

bool sameBlock(const core::Block& a, const core::Block& b) {
  return a.offset == b.offset && a.rows == b.rows && a.cols == b.cols;
}
bool sameBanded(const core::BandedBlock& a, const core::BandedBlock& b) {
  return a.m == b.m && a.n == b.n && sameBlock(a.v, b.v) && sameBlock(a.tau, b.tau);
}

std::vector<std::uint8_t> readBytes(const std::string& path) { return core::readFileBytes(path); }
void writeBytes(const std::string& path, const std::vector<std::uint8_t>& b) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}
std::uint64_t u64At(const std::vector<std::uint8_t>& b, std::size_t at) {
  std::uint64_t v;
  std::memcpy(&v, b.data() + at, 8);
  return v;
}
void setU64(std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v) { std::memcpy(b.data() + at, &v, 8); }
// docs/hss-blob.md: section table at byte 88, 32 bytes per entry {offset, size, xxh64, id, 0}; header xxh64 at 216.
std::size_t sectionOffset(const std::vector<std::uint8_t>& b, int s) { return u64At(b, 88 + 32 * static_cast<std::size_t>(s)); }
std::size_t sectionSize(const std::vector<std::uint8_t>& b, int s) { return u64At(b, 88 + 32 * static_cast<std::size_t>(s) + 8); }
void fixChecksums(std::vector<std::uint8_t>& b) {
  for (int s = 0; s < 4; ++s)
    setU64(b, 88 + 32 * static_cast<std::size_t>(s) + 16, XXH64(b.data() + sectionOffset(b, s), sectionSize(b, s), 0));
  setU64(b, 216, XXH64(b.data(), 216, 0));
}
/// The mutated blob b, checksums recomputed and written to `bad`, fails with `expected` from the file and from memory.
void requireRefused(const std::string& bad, std::vector<std::uint8_t> b, const std::string& expected) {
  fixChecksums(b);
  writeBytes(bad, b);
  CAPTURE(expected);
  REQUIRE_THROWS_AS(core::loadHssBlob(bad), FileError);
  REQUIRE_THROWS_WITH(core::loadHssBlob(bad), bad + ": " + expected);
  REQUIRE_THROWS_WITH(core::loadHssBlobFromMemory(b.data(), b.size(), "mem.hss"), "mem.hss: " + expected);
}

}  // namespace

TEST_CASE("hss_blob: round trip keeps every node field and arena float", "[core]") {
  const std::string dir = test::tmpDir("hss_blob_roundtrip");
  const core::HssMatrix H = makeH(1);
  const core::Rig rig = makeRig(2);
  const core::RigFingerprint fp = core::fingerprint(rig);
  const core::HssOptions opt = makeOptions();
  core::saveHssBlob(dir + "/a.hss", H, opt, fp);
  const core::HssBlob blob = core::loadHssBlobFor(dir + "/a.hss", rig);
  const core::HssMatrix& L = blob.H;
  CHECK(blob.version == 1);
  CHECK(blob.rig == fp);
  CHECK(blob.options.tau == opt.tau);
  CHECK(blob.options.levels == opt.levels);
  CHECK(blob.options.banded == opt.banded);
  CHECK(blob.options.reorder.method == opt.reorder.method);
  CHECK(blob.options.reorder.levels == opt.reorder.levels);
  CHECK(blob.options.reorder.maxPasses == opt.reorder.maxPasses);
  CHECK(blob.options.reorder.seed == opt.reorder.seed);
  CHECK(blob.options.reorder.weightExponent == opt.reorder.weightExponent);
  CHECK(L.nRows == H.nRows);
  CHECK(L.nCols == H.nCols);
  CHECK(L.tau == H.tau);
  CHECK(L.p == H.p);
  CHECK(L.q == H.q);
  CHECK(L.levels == H.levels);
  REQUIRE(L.nodes.size() == H.nodes.size());
  for (std::size_t k = 0; k < H.nodes.size(); ++k) {
    CAPTURE(k);
    const core::HssNode &a = H.nodes[k], &b = L.nodes[k];
    CHECK(a.child[0] == b.child[0]);
    CHECK(a.child[1] == b.child[1]);
    CHECK(a.parent == b.parent);
    CHECK(a.level == b.level);
    CHECK(a.row0 == b.row0);
    CHECK(a.nRows == b.nRows);
    CHECK(a.col0 == b.col0);
    CHECK(a.nCols == b.nCols);
    CHECK(sameBlock(a.D, b.D));
    CHECK(sameBlock(a.U, b.U));
    CHECK(sameBlock(a.V, b.V));
    CHECK(sameBlock(a.B01, b.B01));
    CHECK(sameBlock(a.B10, b.B10));
    CHECK(sameBanded(a.Ub, b.Ub));
    CHECK(sameBanded(a.Vb, b.Vb));
    CHECK(a.uBanded == b.uBanded);
    CHECK(a.vBanded == b.vBanded);
  }
  REQUIRE(L.arenaFloats() == H.arenaFloats());
  REQUIRE(H.arenaFloats() > 0);
  CHECK(std::memcmp(L.arena(), H.arena(), H.arenaFloats() * sizeof(float)) == 0);
  CHECK(L.storageBytes() == H.storageBytes());
  // a banded basis read in place gives the same G
  CHECK((core::bandedDense(L, L.nodes[3].Ub) - core::bandedDense(H, H.nodes[3].Ub)).norm() == 0.0f);
  CHECK(reinterpret_cast<std::uintptr_t>(L.arena()) % 64 == 0);
}

TEST_CASE("hss_blob: loading maps the file and uses the arena in place", "[core]") {
  const std::string dir = test::tmpDir("hss_blob_mmap");
  const core::HssMatrix H = makeH(3);
  const core::Rig rig = makeRig(4);
  const std::string path = std::filesystem::canonical(dir).string() + "/m.hss";
  core::saveHssBlob(path, H, makeOptions(), core::fingerprint(rig));
  core::HssMatrix copy;
  {
    const core::HssBlob blob = core::loadHssBlob(path);
    // find the mapping of `path` in /proc/self/maps
    std::ifstream maps("/proc/self/maps");
    std::string line;
    bool inside = false;
    const auto a = reinterpret_cast<std::uintptr_t>(blob.H.arena());
    while (std::getline(maps, line)) {
      if (line.find(path) == std::string::npos) continue;
      std::uintptr_t lo = 0, hi = 0;
      char dash = 0;
      std::istringstream is(line);
      is >> std::hex >> lo >> dash >> hi;
      if (a >= lo && a + blob.H.arenaFloats() * sizeof(float) <= hi) inside = true;
    }
    CHECK(inside);
    copy = blob.H;  // shares the mapping
  }
  // the copy keeps the mapping alive after the blob is gone
  CHECK(std::memcmp(copy.arena(), H.arena(), H.arenaFloats() * sizeof(float)) == 0);
  REQUIRE_THROWS_WITH(copy.append(Eigen::MatrixXf::Ones(1, 1)), Catch::Contains("external"));
}

TEST_CASE("hss_blob: same input and options give byte-identical files", "[core]") {
  const std::string dir = test::tmpDir("hss_blob_determinism");
  const core::Rig rig = makeRig(5);
  core::saveHssBlob(dir + "/a.hss", makeH(6), makeOptions(), core::fingerprint(rig));
  core::saveHssBlob(dir + "/b.hss", makeH(6), makeOptions(), core::fingerprint(rig));
  const auto a = readBytes(dir + "/a.hss"), b = readBytes(dir + "/b.hss");
  REQUIRE(a.size() > 256);
  CHECK(a == b);
  // 64-byte aligned sections; padding is zero
  for (int s = 0; s < 4; ++s) CHECK(sectionOffset(a, s) % 64 == 0);
  for (std::size_t i = 224; i < 256; ++i) CHECK(a[i] == 0);
  core::saveHssBlob(dir + "/c.hss", makeH(7), makeOptions(), core::fingerprint(rig));
  CHECK(readBytes(dir + "/c.hss") != a);
}

TEST_CASE("hss_blob: truncated, corrupted and foreign files are refused with the reason", "[core]") {
  const std::string dir = test::tmpDir("hss_blob_refuse");
  const core::Rig rig = makeRig(8);
  const std::string good = dir + "/good.hss";
  core::saveHssBlob(good, makeH(9), makeOptions(), core::fingerprint(rig));
  const std::vector<std::uint8_t> bytes = readBytes(good);
  const std::string bad = dir + "/bad.hss";
  auto loadBad = [&](const std::vector<std::uint8_t>& b) {
    writeBytes(bad, b);
    return core::loadHssBlob(bad);
  };

  SECTION("missing file") {
    REQUIRE_THROWS_WITH(core::loadHssBlob(dir + "/none.hss"), Catch::Contains("none.hss") && Catch::Contains("cannot open"));
    REQUIRE_THROWS_WITH(core::loadHssBlob(dir), Catch::Contains("directory"));
  }
  SECTION("truncated") {
    for (std::size_t n : {std::size_t(0), std::size_t(100)}) {
      CAPTURE(n);
      REQUIRE_THROWS_WITH(loadBad(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n))),
                          Catch::Contains("bad.hss") && Catch::Contains("truncated: expected at least 256 bytes") &&
                              Catch::Contains("got " + std::to_string(n)));
    }
    for (std::size_t n : {std::size_t(256), bytes.size() / 2, bytes.size() - 1}) {
      CAPTURE(n);
      REQUIRE_THROWS_WITH(loadBad(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n))),
                          Catch::Contains("truncated: expected " + std::to_string(bytes.size()) + " bytes, got " +
                                          std::to_string(n)));
    }
    std::vector<std::uint8_t> longer = bytes;
    longer.push_back(0);
    REQUIRE_THROWS_WITH(loadBad(longer), Catch::Contains("trailing data"));
  }
  SECTION("bad magic and version") {
    std::vector<std::uint8_t> b = bytes;
    b[0] = 'X';
    REQUIRE_THROWS_WITH(loadBad(b), Catch::Contains("bad magic"));
    b = bytes;
    b[8] = 5;  // 1 to 4 are read (2 = 1 + the error budget record, 3 = 2 + block precisions, 4 = 3 + global tau)
    REQUIRE_THROWS_WITH(loadBad(b), Catch::Contains("unsupported version 5") && Catch::Contains("versions 1 to 4"));
  }
  SECTION("bit flips: header and each section") {
    std::vector<std::uint8_t> b = bytes;
    b[20] ^= 0x10;  // H.tau
    REQUIRE_THROWS_WITH(loadBad(b), Catch::Contains("checksum mismatch in section header"));
    const char* names[4] = {"p", "q", "nodes", "arena"};
    for (int s = 0; s < 4; ++s) {
      CAPTURE(s);
      b = bytes;
      const std::size_t at = sectionOffset(b, s) + sectionSize(b, s) / 2;
      b[at] ^= 0x01;
      REQUIRE_THROWS_WITH(loadBad(b), Catch::Contains(std::string("checksum mismatch in section ") + names[s]));
    }
  }
  SECTION("consistent checksums but an inconsistent node table or permutation") {
    std::vector<std::uint8_t> b = bytes;
    // node 3, field D.rows (record byte 48): 12 -> 11
    const std::size_t at = sectionOffset(b, 2) + 3 * 200 + 48;
    std::int32_t rows = 11;
    std::memcpy(b.data() + at, &rows, 4);
    fixChecksums(b);
    REQUIRE_THROWS_WITH(loadBad(b), Catch::Contains("inconsistent node table") && Catch::Contains("node 3 D: expected 12x2, got 11x2"));
    b = bytes;
    std::int32_t dup = 0;
    std::memcpy(b.data() + sectionOffset(b, 0) + 4, &dup, 4);
    std::memcpy(b.data() + sectionOffset(b, 0), &dup, 4);
    fixChecksums(b);
    REQUIRE_THROWS_WITH(loadBad(b), Catch::Contains("p: not a permutation"));
    b = bytes;
    std::int32_t parent = 5;
    std::memcpy(b.data() + sectionOffset(b, 2) + 1 * 200 + 8, &parent, 4);  // node 1 parent -> 5
    fixChecksums(b);
    REQUIRE_THROWS_WITH(loadBad(b), Catch::Contains("node 1: parent 5 must precede it"));
  }
  SECTION("header codes outside the banded mode and reorder method name tables") {
    std::vector<std::uint8_t> b = bytes;
    const std::uint32_t code = 3;
    std::memcpy(b.data() + 32, &code, 4);  // banded mode
    fixChecksums(b);
    REQUIRE_THROWS_WITH(loadBad(b), Catch::Contains("header: banded mode: expected 0..2 (none, all, transfer), got 3"));
    b = bytes;
    std::memcpy(b.data() + 36, &code, 4);  // reorder method
    fixChecksums(b);
    REQUIRE_THROWS_WITH(loadBad(b), Catch::Contains("header: reorder method: expected 0..2 (none, kl, metis), got 3"));
  }
  SECTION("made for another rig") {
    CHECK_NOTHROW(core::loadHssBlobFor(good, rig));
    core::Rig other = rig;
    other.B(3, 2) += 1.0f;
    REQUIRE_THROWS_WITH(core::loadHssBlobFor(good, other),
                        Catch::Contains("good.hss: made for another rig: blob has V=16, T=8, hash=0x") &&
                            Catch::Contains("rig has V=16, T=8, hash=0x"));
    core::Rig smaller = makeRig(8);
    smaller.n.conservativeResize(15, 3);
    smaller.B.conservativeResize(45, 8);
    REQUIRE_THROWS_WITH(core::loadHssBlobFor(good, smaller), Catch::Contains("rig has V=15, T=8"));
  }
}

TEST_CASE("hss_blob: fingerprint and save validation", "[core]") {
  const core::Rig a = makeRig(10);
  core::Rig b = a;
  CHECK(core::fingerprint(a) == core::fingerprint(b));
  b.n(0, 0) += 1e-3f;
  CHECK(core::fingerprint(a) != core::fingerprint(b));
  CHECK(core::fingerprint(a).nVertices == 16);
  CHECK(core::fingerprint(a).nTargets == 8);
  REQUIRE_THROWS_WITH(core::fingerprint(a.n, Eigen::MatrixXf::Zero(47, 8)), Catch::Contains("expected 48 rows") && Catch::Contains("got 47"));

  const std::string dir = test::tmpDir("hss_blob_save");
  core::HssMatrix H = makeH(11);
  core::RigFingerprint wrong = core::fingerprint(a);
  wrong.nVertices = 15;
  REQUIRE_THROWS_WITH(core::saveHssBlob(dir + "/x.hss", H, makeOptions(), wrong), Catch::Contains("x.hss") && Catch::Contains("got V=15"));
  H.nodes[5].D.rows = 11;
  REQUIRE_THROWS_WITH(core::saveHssBlob(dir + "/y.hss", H, makeOptions(), core::fingerprint(a)),
                      Catch::Contains("y.hss: cannot save an inconsistent HssMatrix") && Catch::Contains("node 5 D"));
  CHECK(!std::filesystem::exists(dir + "/y.hss"));
}

TEST_CASE("hss_blob: a version-1 file made by the code before the budget record still loads, byte for byte", "[core]") {
  // tests/core/data/hss-blob-v1.hss: buildHss(localizedTargets(64, 8, 3), tau 1e-3, banded all, 2 levels), fingerprint
  // of zero positions, written by saveHssBlob before version 2 existed.
  const std::string fixture = test::sourceDir() + "/tests/core/data/hss-blob-v1.hss";
  const core::HssBlob blob = core::loadHssBlob(fixture);
  CHECK(blob.version == 1);
  CHECK_FALSE(blob.budget.has_value());
  CHECK(blob.H.nRows == 192);
  CHECK(blob.H.nCols == 8);
  CHECK(blob.options.banded == core::BandedMode::All);
  // Saved again without a budget: the same version-1 bytes.
  const std::string dir = test::tmpDir("hss_blob_v1_fixture");
  core::saveHssBlob(dir + "/again.hss", blob.H, blob.options, blob.rig);
  CHECK(readBytes(dir + "/again.hss") == readBytes(fixture));
}

TEST_CASE("hss_blob: the error budget record round-trips (version 2) and is validated", "[core]") {
  const std::string dir = test::tmpDir("hss_blob_budget");
  const core::Rig rig = makeRig(11);
  const core::HssMatrix H = makeH(12);
  core::ErrorBudget b;
  b.relativeError = 2e-3f;
  b.maxVertexError = 0.01f;
  b.metRelativeError = 1.5e-3f;
  b.metMaxVertexError = 0.008f;
  b.mmPerMeshUnit = 10.0f;
  core::saveHssBlob(dir + "/b.hss", H, makeOptions(), core::fingerprint(rig), &b);
  core::saveHssBlob(dir + "/n.hss", H, makeOptions(), core::fingerprint(rig));
  const core::HssBlob L = core::loadHssBlobFor(dir + "/b.hss", rig);
  CHECK(L.version == 2);
  REQUIRE(L.budget.has_value());
  CHECK(L.budget->relativeError == b.relativeError);
  CHECK(L.budget->maxVertexError == b.maxVertexError);
  CHECK(L.budget->metRelativeError == b.metRelativeError);
  CHECK(L.budget->metMaxVertexError == b.metMaxVertexError);
  CHECK(L.budget->mmPerMeshUnit == b.mmPerMeshUnit);
  CHECK(L.budget->met());
  CHECK(core::loadHssBlob(dir + "/n.hss").version == 1);
  CHECK_FALSE(core::loadHssBlob(dir + "/n.hss").budget.has_value());
  // Only the version, the header checksum and the budget record differ from the version-1 file.
  const auto v2 = readBytes(dir + "/b.hss"), v1 = readBytes(dir + "/n.hss");
  REQUIRE(v2.size() == v1.size());
  for (std::size_t i = 0; i < v1.size(); ++i)
    if (i != 8 && (i < 216 || i >= 224) && (i < 224 || i >= 256)) REQUIRE(v1[i] == v2[i]);
  CHECK(std::equal(v2.begin() + 256, v2.end(), v1.begin() + 256));

  const std::string bad = dir + "/bad.hss";
  std::vector<std::uint8_t> c = v2;
  c[230] ^= 0x01;  // the max vertex error limit
  writeBytes(bad, c);
  REQUIRE_THROWS_WITH(core::loadHssBlob(bad), Catch::Contains("bad.hss") &&
                                                  Catch::Contains("checksum mismatch in section budget"));
  c = v2;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(c.data() + 236, &nan, 4);  // met max vertex error, checksum made to match
  const std::uint64_t h = XXH64(c.data() + 224, 24, 0);
  std::memcpy(c.data() + 248, &h, 8);
  writeBytes(bad, c);
  REQUIRE_THROWS_WITH(core::loadHssBlob(bad),
                      Catch::Contains("budget: met max vertex error: expected a finite value >= 0, got NaN"));
  core::ErrorBudget neg = b;
  neg.relativeError = -1.0f;
  REQUIRE_THROWS_WITH(core::saveHssBlob(dir + "/neg.hss", H, makeOptions(), core::fingerprint(rig), &neg),
                      Catch::Contains("neg.hss") && Catch::Contains("relativeError"));
  CHECK_FALSE(std::filesystem::exists(dir + "/neg.hss"));
  core::ErrorBudget missed = b;
  missed.metRelativeError = 3e-3f;
  CHECK_FALSE(missed.met());
}

// Issue 15: blobs whose checksums are valid (anyone can recompute an xxhash) but whose contents are not are refused
// by the structural checks, from a file (mmap) and from memory alike, before any sweep could run.
TEST_CASE("hss_blob: valid checksums over an invalid structure or arena are refused, mapped or in memory", "[core]") {
  const std::string dir = test::tmpDir("hss_blob_structure");
  const core::Rig rig = makeRig(8);
  const std::string good = dir + "/good.hss";
  core::saveHssBlob(good, makeH(9), makeOptions(), core::fingerprint(rig));
  const std::vector<std::uint8_t> bytes = readBytes(good);
  const std::string bad = dir + "/bad.hss";
  auto setI32 = [](std::vector<std::uint8_t>& b, std::size_t at, std::int32_t v) { std::memcpy(b.data() + at, &v, 4); };
  auto node = [&](const std::vector<std::uint8_t>& b, int k, std::size_t field) {
    return sectionOffset(b, 2) + 200 * static_cast<std::size_t>(k) + field;
  };
  auto refuse = [&](std::vector<std::uint8_t> b, const std::string& expected) { requireRefused(bad, b, expected); };
  REQUIRE_NOTHROW(core::loadHssBlobFromMemory(bytes.data(), bytes.size(), "mem.hss"));

  SECTION("a level count larger than the tree's") {
    std::vector<std::uint8_t> b = bytes;
    setI32(b, 64, 5);  // 3 levels
    refuse(b, "inconsistent node table: HssMatrix: level 3: expected nodes, got none");
  }
  SECTION("a level count of 2^32 - 1 is refused before anything is allocated") {
    std::vector<std::uint8_t> b = bytes;
    setI32(b, 64, -1);
    refuse(b, "header: 7 nodes in 4294967295 levels: expected >= 1 node in 1..64 levels, no more levels than nodes");
  }
  SECTION("an inner node turned leaf, its subtree orphaned") {
    std::vector<std::uint8_t> b = bytes;
    setI32(b, node(b, 1, 0), -1);
    setI32(b, node(b, 1, 4), -1);
    refuse(b, "inconsistent node table: HssMatrix node 1: a leaf above the last level 2 (expected every leaf there, "
              "and only leaves)");
  }
  SECTION("a block offset that wraps around") {
    std::vector<std::uint8_t> b = bytes;
    const std::uint64_t wrap = ~std::uint64_t(0) - 3;  // + 24 floats wraps to 20
    std::memcpy(b.data() + node(b, 3, 40), &wrap, 8);
    refuse(b, "inconsistent node table: HssMatrix node 3 D: block [18446744073709551612, +24) lies outside the arena of " +
                  std::to_string(makeH(9).arenaFloats()) + " floats");
  }
  SECTION("a leaf's rows outside the matrix") {
    std::vector<std::uint8_t> b = bytes;
    setI32(b, node(b, 6, 16), 480);  // row0 of the last leaf
    refuse(b, "inconsistent node table: HssMatrix node 2: children do not split its ranges");
    b = bytes;
    setI32(b, node(b, 0, 20), 4800);  // the root's rows
    refuse(b, "inconsistent node table: HssMatrix: root (node 0): expected rows [0, 48), columns [0, 8), parent -1, "
              "level 0; got rows [0, +4800), columns [0, +8), parent -1, level 0");
  }
  SECTION("a rank larger than its basis") {
    std::vector<std::uint8_t> b = bytes;
    // node 5's dense U (record byte 56: block U = offset u64, rows i32, cols i32): cols 2 -> 13 > 12 rows
    setI32(b, node(b, 5, 56 + 12), 13);
    // the parent's transfer blocks are sized by the children's ranks, so it is caught there first
    refuse(b, "inconsistent node table: HssMatrix node 2 B01: expected 13x1, got 2x1");
  }
  SECTION("NaN or Inf in the arena") {
    for (float v : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
      std::vector<std::uint8_t> b = bytes;
      std::memcpy(b.data() + sectionOffset(b, 3) + 4 * 17, &v, 4);
      refuse(b, std::string("arena: expected finite values, got ") + (std::isnan(v) ? "NaN" : "inf") + " at float 17");
    }
  }
  SECTION("q not a permutation") {
    std::vector<std::uint8_t> b = bytes;
    setI32(b, sectionOffset(b, 1) + 4 * 3, 8);
    refuse(b, "inconsistent node table: HssMatrix: q: not a permutation (entry 3 = 8)");
  }
}

TEST_CASE("hss_blob: fp16 / bf16 blocks round-trip (version 3) with their precision, budget or not", "[core]") {
  const std::string dir = test::tmpDir("hss_blob_precision");
  const core::Rig rig = makeRig(13);
  for (core::Precision p : {core::Precision::F16, core::Precision::BF16}) {
    const core::HssMatrix H = core::withPrecision(makeH(14), p);  // banded and dense bases, leaves and inner nodes
    for (bool withBudget : {false, true}) {
      CAPTURE(core::toString(p), withBudget);
      core::ErrorBudget b;
      b.relativeError = 3e-3f;
      b.metRelativeError = 2e-3f;
      const std::string path = dir + "/h.hss";
      core::saveHssBlob(path, H, makeOptions(), core::fingerprint(rig), withBudget ? &b : nullptr);
      const core::HssBlob L = core::loadHssBlobFor(path, rig);
      REQUIRE(L.version == 3);
      REQUIRE(L.budget.has_value() == withBudget);
      if (withBudget) REQUIRE(L.budget->relativeError == b.relativeError);
      REQUIRE(L.options.precision == p);
      REQUIRE(L.H.arenaFloats() == H.arenaFloats());
      REQUIRE(std::memcmp(L.H.arena(), H.arena(), 4 * H.arenaFloats()) == 0);
      for (std::size_t k = 0; k < H.nodes.size(); ++k) {
        const core::HssNode& x = H.nodes[k];
        const core::HssNode& y = L.H.nodes[k];
        for (auto [a, c] : {std::pair{&x.D, &y.D}, std::pair{&x.U, &y.U}, std::pair{&x.V, &y.V},
                            std::pair{&x.B01, &y.B01}, std::pair{&x.B10, &y.B10}}) {
          REQUIRE(sameBlock(*a, *c));
          REQUIRE(a->precision == c->precision);
        }
        REQUIRE(sameBanded(x.Ub, y.Ub));
        REQUIRE(sameBanded(x.Vb, y.Vb));
        REQUIRE(x.Ub.v.precision == y.Ub.v.precision);
        REQUIRE(x.Vb.v.precision == y.Vb.v.precision);
      }
      Eigen::VectorXf w = Eigen::VectorXf::LinSpaced(8, -1.0f, 1.0f), d0(48), d1(48);
      core::hssMatvec(H, w.data(), 1, d0.data());
      core::hssMatvec(L.H, w.data(), 1, d1.data());
      REQUIRE(d0 == d1);
      // deterministic: saved again, the same bytes
      core::saveHssBlob(dir + "/again.hss", L.H, L.options, L.rig, L.budget ? &*L.budget : nullptr);
      REQUIRE(readBytes(dir + "/again.hss") == readBytes(path));
    }
  }
}

TEST_CASE("hss_blob: a version-2 file made before version 3 still loads, byte for byte", "[core]") {
  // tests/core/data/hss-blob-v2.hss: saveHssBlob(makeH(12), makeOptions(), fingerprint(makeRig(11)), budget {2e-3,
  // 0.01, 1.5e-3, 0.008, 10}) written by the code before version 3 existed (branch forms, 2026-12-17).
  const std::string fixture = test::sourceDir() + "/tests/core/data/hss-blob-v2.hss";
  const core::HssBlob blob = core::loadHssBlobFor(fixture, makeRig(11));
  CHECK(blob.version == 2);
  REQUIRE(blob.budget.has_value());
  CHECK(blob.budget->relativeError == 2e-3f);
  CHECK(blob.budget->mmPerMeshUnit == 10.0f);
  CHECK_FALSE(blob.H.anyHalf());
  CHECK(blob.options.precision == core::Precision::F32);
  const std::string dir = test::tmpDir("hss_blob_v2_fixture");
  core::saveHssBlob(dir + "/again.hss", blob.H, blob.options, blob.rig, &*blob.budget);
  CHECK(readBytes(dir + "/again.hss") == readBytes(fixture));
  core::saveHssBlob(dir + "/again.hss", makeH(12), makeOptions(), blob.rig, &*blob.budget);
  CHECK(readBytes(dir + "/again.hss") == readBytes(fixture));
}

TEST_CASE("hss_blob: corrupt version-3 fields are refused naming the section, field and value", "[core]") {
  const std::string dir = test::tmpDir("hss_blob_precision_bad");
  const core::Rig rig = makeRig(15);
  const core::HssMatrix H = core::withPrecision(makeH(16), core::Precision::F16);
  const std::string good = dir + "/good.hss";
  core::saveHssBlob(good, H, makeOptions(), core::fingerprint(rig));
  const std::vector<std::uint8_t> bytes = readBytes(good);
  const std::string bad = dir + "/bad.hss";
  auto setU32 = [](std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) { std::memcpy(b.data() + at, &v, 4); };
  auto u32At = [](const std::vector<std::uint8_t>& b, std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, b.data() + at, 4);
    return v;
  };
  auto precisionWord = [&](const std::vector<std::uint8_t>& b, int k) { return sectionOffset(b, 2) + 200 * static_cast<std::size_t>(k) + 36; };
  auto arenaByte = [&](const std::vector<std::uint8_t>& b, const core::Block& blk, std::size_t value) {
    return sectionOffset(b, 3) + 4 * blk.offset + 2 * value;
  };
  auto refuse = [&](std::vector<std::uint8_t> b, const std::string& expected) { requireRefused(bad, b, expected); };
  REQUIRE(u32At(bytes, 8) == 3);
  REQUIRE(u32At(bytes, precisionWord(bytes, 3)) != 0);
  SECTION("a precision code outside the table") {
    std::vector<std::uint8_t> b = bytes;
    setU32(b, precisionWord(b, 3), (u32At(b, precisionWord(b, 3)) & ~0xf0u) | 0x70u);  // U of node 3
    refuse(b, "section nodes: node 3: U precision: expected 0..2 (fp32, fp16, bf16), got 7");
  }
  SECTION("reserved bits of the precision word") {
    std::vector<std::uint8_t> b = bytes;
    const std::uint32_t w = u32At(b, precisionWord(b, 5)) | 0x80000000u;
    setU32(b, precisionWord(b, 5), w);
    std::ostringstream hex;
    hex << "0x" << std::hex << w;
    refuse(b, "section nodes: node 5: precision word " + hex.str() + ": expected bits 28..31 zero");
  }
  SECTION("an infinite fp16 value") {
    std::vector<std::uint8_t> b = bytes;
    const core::Block& U = H.nodes[5].U;
    REQUIRE(U.precision == core::Precision::F16);
    const std::size_t at = arenaByte(b, U, 3);
    b[at] = 0x00;
    b[at + 1] = 0x7c;
    refuse(b, "arena: node 5 U (fp16, floats [" + std::to_string(U.offset) + ", +" + std::to_string(U.words()) +
                  ")): expected finite values, got 0x7c00 at value 3");
  }
  SECTION("nonzero padding after an odd count of halves") {
    const core::Block* odd = nullptr;
    int node = -1;
    for (std::size_t k = 0; k < H.nodes.size() && !odd; ++k)
      for (const core::Block* blk : {&H.nodes[k].B01, &H.nodes[k].V, &H.nodes[k].D, &H.nodes[k].Vb.v})
        if (blk->precision == core::Precision::F16 && blk->size() % 2 == 1) {
          odd = blk;
          node = static_cast<int>(k);
          break;
        }
    REQUIRE(odd);
    std::vector<std::uint8_t> b = bytes;
    const std::size_t at = arenaByte(b, *odd, odd->size());
    b[at] = 0x01;
    const core::HssNode& on = H.nodes[static_cast<std::size_t>(node)];
    const char* name = odd == &on.B01 ? "B01" : odd == &on.V ? "V" : odd == &on.D ? "D" : "Vb v";
    refuse(b, "arena: node " + std::to_string(node) + " " + name + " (fp16, floats [" + std::to_string(odd->offset) +
                  ", +" + std::to_string(odd->words()) + ")): padding after value " + std::to_string(odd->size()) +
                  ": expected 0, got 0x1");
  }
  SECTION("an unknown header flag") {
    std::vector<std::uint8_t> b = bytes;
    setU32(b, 16, u32At(b, 16) | 4u);
    refuse(b, "header: unknown flags " + std::to_string(u32At(b, 16) | 4u));
  }
  SECTION("a version-2 file with a precision word") {
    std::vector<std::uint8_t> b = bytes;
    setU32(b, 8, 2);
    setU32(b, 16, u32At(b, 16));
    refuse(b, "checksum mismatch in section budget");  // v2 requires the budget record, absent here
  }
}

TEST_CASE("hss_blob: the global truncation is recorded (version 4), with or without a budget and half blocks", "[core]") {
  const std::string dir = test::tmpDir("hss_blob_global_tau");
  const core::Rig rig = makeRig(17);
  core::ErrorBudget budget;
  budget.relativeError = 3e-3f;
  budget.metRelativeError = 2e-3f;
  for (bool half : {false, true})
    for (bool withBudget : {false, true}) {
      CAPTURE(half, withBudget);
      core::HssMatrix H = makeH(18);
      if (half) H = core::withPrecision(H, core::Precision::F16);
      const std::string plain = dir + "/plain.hss", global = dir + "/global.hss";
      core::HssOptions opt = makeOptions();
      core::saveHssBlob(plain, H, opt, core::fingerprint(rig), withBudget ? &budget : nullptr);
      opt.globalTau = 4.5e-5f;
      core::saveHssBlob(global, H, opt, core::fingerprint(rig), withBudget ? &budget : nullptr);
      const core::HssBlob P = core::loadHssBlobFor(plain, rig), G = core::loadHssBlobFor(global, rig);
      CHECK(P.version == (half ? 3u : withBudget ? 2u : 1u));  // without it: the older version, as before
      CHECK(P.options.globalTau == 0.0f);
      REQUIRE(G.version == 4);
      CHECK(G.options.globalTau == 4.5e-5f);
      CHECK(G.options.precision == P.options.precision);
      REQUIRE(G.budget.has_value() == withBudget);
      if (withBudget) CHECK(G.budget->metRelativeError == budget.metRelativeError);
      // the same matrix: only the version, flags, checksums and the record's global-tau word differ
      const std::vector<std::uint8_t> p = readBytes(plain), g = readBytes(global);
      REQUIRE(p.size() == g.size());
      CHECK(std::equal(g.begin() + 256, g.end(), p.begin() + 256));  // an all-fp32 node's precision word is 0
      for (std::size_t i = 0; i < 256; ++i)
        if (i != 8 && i != 16 && (i < 216 || i >= 224) && i < 244) REQUIRE(p[i] == g[i]);
      CHECK(std::memcmp(G.H.arena(), P.H.arena(), 4 * P.H.arenaFloats()) == 0);
      // deterministic
      core::saveHssBlob(dir + "/again.hss", G.H, G.options, G.rig, G.budget ? &*G.budget : nullptr);
      CHECK(readBytes(dir + "/again.hss") == g);
    }
  const core::HssMatrix H = makeH(18);
  core::HssOptions opt = makeOptions();
  opt.globalTau = std::numeric_limits<float>::quiet_NaN();
  REQUIRE_THROWS_WITH(core::saveHssBlob(dir + "/nan.hss", H, opt, core::fingerprint(rig)),
                      Catch::Contains("nan.hss") && Catch::Contains("options.globalTau: expected a finite value in [0, 1), got NaN"));
  CHECK_FALSE(std::filesystem::exists(dir + "/nan.hss"));

  // corrupt records, checksums made to match, are refused naming the field and value
  opt.globalTau = 4.5e-5f;
  const std::string good = dir + "/good.hss", bad = dir + "/bad.hss";
  core::saveHssBlob(good, H, opt, core::fingerprint(rig));
  const std::vector<std::uint8_t> bytes = readBytes(good);
  auto withRecord = [&](std::size_t at, float v) {
    std::vector<std::uint8_t> b = bytes;
    std::memcpy(b.data() + at, &v, 4);
    setU64(b, 248, XXH64(b.data() + 224, 24, 0));
    return b;
  };
  requireRefused(bad, withRecord(244, -1.0f), "header: global tau: expected a finite value in (0, 1), got -1");
  requireRefused(bad, withRecord(244, std::numeric_limits<float>::infinity()),
                 "header: global tau: expected a finite value in (0, 1), got inf");
  requireRefused(bad, withRecord(232, 1e-3f), "budget: expected zero fields without header flag bit 1 (no budget recorded)");
  std::vector<std::uint8_t> b = bytes;
  b[244] ^= 0x01;
  writeBytes(bad, b);
  REQUIRE_THROWS_WITH(core::loadHssBlob(bad), Catch::Contains("checksum mismatch in section budget"));
  b = bytes;  // a version-3 file cannot carry the flag
  b[8] = 3;
  requireRefused(bad, b, "header: unknown flags " + std::to_string(b[16]));
}
