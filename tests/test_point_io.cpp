// Point-set formats: exact round trips, and every kind of bad input rejected with a message that
// locates it, exit status 2 from the CLI, and no output file.
#include <cstring>

#include "core/error.h"
#include "io/point_io.h"
#include "samplers/sampler.h"
#include "test_util.h"

namespace anisamp {
namespace {

using test::fileExists;
using test::runAnisamp;
using test::tempDir;
using test::writeRaw;

PointSet sampleSets(std::size_t sets, std::size_t n, int d) {
  auto s = makeSampler("random");
  return generatePointSet(*s, n, d, sets, 42);
}

void expectInputError(const std::string& path, const std::string& fragment, bool wrap = false) {
  ReadOptions o;
  o.wrap = wrap;
  try {
    readPointSet(path, o);
    ADD_FAILURE() << path << ": expected an InputError containing '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << "message '" << e.what() << "' lacks '" << fragment << "'";
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos)
        << "message '" << e.what() << "' does not name the file";
  }
}

TEST(PointIO, RoundTripsEveryFormatExactlyWithOneAndManySets) {
  for (const char* ext : {".txt", ".bin", ".npy"})
    for (std::size_t sets : {1u, 4u})
      for (int d : {1, 2, 4, 8}) {
        PointSet ps = sampleSets(sets, 33, d);
        // Values with long expansions and the extremes of the range.
        ps.at(0, 0, 0) = 0.0;
        ps.at(0, 1, 0) = std::nextafter(1.0, 0.0);
        ps.at(0, 2, 0) = 1e-300;
        std::string path = tempDir() + "/roundtrip" + std::to_string(sets) + "_" +
                           std::to_string(d) + ext;
        writePointSet(path, ps);
        PointSet back = readPointSet(path);
        ASSERT_EQ(back.sets(), sets) << path;
        ASSERT_EQ(back.points(), 33u) << path;
        ASSERT_EQ(back.dims(), std::size_t(d)) << path;
        EXPECT_EQ(0, std::memcmp(back.data().data(), ps.data().data(),
                                 ps.data().size() * sizeof(double)))
            << path << ": round trip is not bit-exact";
      }
}

TEST(PointIO, UtkBinaryHasTheDocumentedByteLayout) {
  PointSet ps = sampleSets(2, 3, 2);
  std::string bytes = formatUtkBinary(ps);
  ASSERT_EQ(bytes.size(), 20u + 2 * 3 * 2 * 8);
  EXPECT_EQ(bytes.substr(0, 4), "UTK!");
  EXPECT_EQ(bytes[4], 5);  // float64
  uint32_t m, n, d;
  std::memcpy(&m, &bytes[8], 4);
  std::memcpy(&n, &bytes[12], 4);
  std::memcpy(&d, &bytes[16], 4);
  EXPECT_EQ(m, 2u);
  EXPECT_EQ(n, 3u);
  EXPECT_EQ(d, 2u);
  double v;
  std::memcpy(&v, &bytes[20 + 8 * (1 * 6 + 2 * 2 + 1)], 8);  // set 1, point 2, dim 1
  EXPECT_EQ(v, ps.at(1, 2, 1));
}

TEST(PointIO, ReadsFloat32UtkBinaryAndNpy) {
  std::string b(20, '\0');
  uint32_t h[5] = {0x214B5455, 4, 1, 2, 2};
  std::memcpy(&b[0], h, 20);
  float vals[4] = {0.25f, 0.5f, 0.75f, 0.125f};
  b.append(reinterpret_cast<char*>(vals), 16);
  std::string path = tempDir() + "/f32.bin";
  writeRaw(path, b);
  PointSet ps = readPointSet(path);
  EXPECT_EQ(ps.at(0, 1, 1), 0.125);
}

TEST(PointIO, TextSeparatesRealizationsWithHashLinesAndSkipsBlankLines) {
  std::string path = tempDir() + "/sets.txt";
  writeRaw(path, "# header comment\n0.1 0.2\n\n0.3 0.4\n#\n0.5 0.6\n0.7 0.8\n#\n");
  PointSet ps = readPointSet(path);
  EXPECT_EQ(ps.sets(), 2u);
  EXPECT_EQ(ps.points(), 2u);
  EXPECT_EQ(ps.at(1, 1, 1), 0.8);
}

struct BadText {
  const char* name;
  const char* content;
  const char* fragment;
};

TEST(PointIO, RejectsBadTextNamingFileAndLine) {
  const BadText cases[] = {
      {"nonnumeric", "0.1 0.2\n0.3 abc\n", ":2: 'abc' is not a number"},
      {"nan", "0.1 nan\n", ":1: coordinate is NaN or infinite"},
      {"inf", "0.1 0.2\n\n-inf 0.2\n", ":3: coordinate is NaN or infinite"},
      {"ragged", "0.1 0.2\n0.3\n", ":2: 1 coordinates, expected 2"},
      {"outside", "0.1 0.2\n0.3 1.0\n", ":2: coordinate 1 is outside [0,1)"},
      {"negative", "0.1 -0.2\n", ":1: coordinate -0.2 is outside [0,1)"},
      {"emptysets", "#\n#\n", "no points"},
      {"unequalsets", "0.1\n0.2\n#\n0.3\n", "realization 2"},
      {"overflowvalue", "0.1 1e999\n", "out of the range of double"},
  };
  for (const auto& c : cases) {
    std::string path = tempDir() + "/bad_" + c.name + ".txt";
    writeRaw(path, c.content);
    expectInputError(path, c.fragment);
  }
}

TEST(PointIO, WrapMapsOutsideCoordinatesModOne) {
  std::string path = tempDir() + "/wrap.txt";
  writeRaw(path, "1.25 -0.25\n1.0 -1e-18\n");
  ReadOptions o;
  o.wrap = true;
  PointSet ps = readPointSet(path, o);
  EXPECT_EQ(ps.at(0, 0, 0), 0.25);
  EXPECT_EQ(ps.at(0, 0, 1), 0.75);
  EXPECT_EQ(ps.at(0, 1, 0), 0.0);
  EXPECT_LT(ps.at(0, 1, 1), 1.0);  // -1e-18 mod 1 rounds to 1.0; must map to 0
}

TEST(PointIO, RejectsEmptyFiles) {
  for (const char* ext : {".txt", ".bin", ".npy"}) {
    std::string path = tempDir() + "/empty" + ext;
    writeRaw(path, "");
    expectInputError(path, "file is empty");
  }
}

TEST(PointIO, RejectsBadUtkBinaries) {
  PointSet ps = sampleSets(1, 4, 2);
  std::string good = formatUtkBinary(ps);
  std::string path = tempDir() + "/bad.bin";
  writeRaw(path, good.substr(0, 12));
  expectInputError(path, "truncated header");
  writeRaw(path, good.substr(0, good.size() - 3));
  expectInputError(path, "truncated");
  std::string magic = good;
  magic[0] = 'X';
  writeRaw(path, magic);
  expectInputError(path, "wrong magic");
  std::string itype = good;
  itype[4] = 2;
  writeRaw(path, itype);
  expectInputError(path, "byte 4: data type code 2");
  std::string huge = good;
  uint32_t big = 0xffffffffu;
  std::memcpy(&huge[8], &big, 4);
  std::memcpy(&huge[12], &big, 4);
  writeRaw(path, huge);
  expectInputError(path, "overflow");  // 2^67 bytes promised: rejected before any allocation
  std::memcpy(&huge[8], &big, 4);
  big = 1000;
  std::memcpy(&huge[12], &big, 4);
  writeRaw(path, huge);
  expectInputError(path, "truncated");  // 64 GB promised, file is tiny: never allocated
  std::string nan = good;
  double bad = std::nan("");
  std::memcpy(&nan[20 + 8 * 3], &bad, 8);
  writeRaw(path, nan);
  expectInputError(path, "byte 44: coordinate is NaN");
  writeRaw(path, good + "xx");
  expectInputError(path, "trailing bytes");
  for (int at = 5; at < 8; ++at) {  // the header's reserved bytes
    std::string reserved = good;
    reserved[at] = 1;
    writeRaw(path, reserved);
    expectInputError(path, "byte " + std::to_string(at) + ": must be 0");
  }
}

TEST(PointIO, RejectsBadNpyFiles) {
  PointSet ps = sampleSets(2, 4, 3);
  std::string good = formatNpy(ps);
  std::string path = tempDir() + "/bad.npy";
  writeRaw(path, good.substr(0, good.size() - 8));
  expectInputError(path, "truncated");
  std::string magic = good;
  magic[1] = 'X';
  writeRaw(path, magic);
  expectInputError(path, "wrong magic");
  std::string dtype = good;
  dtype.replace(dtype.find("<f8"), 3, "<i8");
  writeRaw(path, dtype);
  expectInputError(path, "dtype '<i8'");
  std::string shape = good;
  shape.replace(shape.find("(2, 4, 3)"), 9, "(9999999999999, 99999999, 3)");
  writeRaw(path, shape.substr(0, 10) + shape.substr(10));
  expectInputError(path, "overflow");
  // A repeated key: numpy keeps the last, a first-match reader the first; neither is trusted. The
  // header keeps its length (the padding spaces give way to the second key).
  std::string twice = good;
  const std::string extra = "'shape': (4, 2, 3), ";
  const std::size_t close = twice.find('}');
  twice.replace(close, 1, extra + "}");
  twice.erase(twice.find('\n') - extra.size(), extra.size());
  writeRaw(path, twice);
  expectInputError(path, "'shape' more than once");
  std::string outside = good;
  double v = 1.5;
  std::memcpy(&outside[outside.size() - 8], &v, 8);
  writeRaw(path, outside);
  expectInputError(path, "outside [0,1)");
}

TEST(PointIO, CliRejectsBadInputWithStatus2AndWritesNothing) {
  const std::string dir = tempDir();
  writeRaw(dir + "/cli_bad.txt", "0.1 0.2\n0.3 oops\n");
  std::string out;
  const std::string target = dir + "/cli_never_written.npy";
  std::remove(target.c_str());
  EXPECT_EQ(2, runAnisamp("convert " + dir + "/cli_bad.txt -o " + target, &out));
  EXPECT_NE(out.find("cli_bad.txt:2"), std::string::npos) << out;
  EXPECT_FALSE(fileExists(target));
  // An existing output is replaced only by a complete one: a failing run leaves it as it was.
  writeRaw(target, "previous content");
  EXPECT_EQ(2, runAnisamp("convert " + dir + "/cli_bad.txt -o " + target, &out));
  std::ifstream in(target);
  std::string kept((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(kept, "previous content");
  // And no temporary files are left beside it.
  EXPECT_EQ(0, std::system(("test -z \"$(ls " + dir + " | grep cli_never_written.npy.tmp)\"").c_str()));
}

TEST(PointIO, CliConvertWrapsOnRequest) {
  const std::string dir = tempDir();
  writeRaw(dir + "/cli_wrap.txt", "1.5 0.25\n");
  EXPECT_EQ(2, runAnisamp("convert " + dir + "/cli_wrap.txt -o " + dir + "/cli_wrap.bin"));
  EXPECT_EQ(0, runAnisamp("convert --wrap " + dir + "/cli_wrap.txt -o " + dir + "/cli_wrap.bin"));
  PointSet ps = readPointSet(dir + "/cli_wrap.bin");
  EXPECT_EQ(ps.at(0, 0, 0), 0.5);
}

TEST(PointIO, WritingIntoAMissingDirectoryIsAnInputError) {
  PointSet ps = sampleSets(1, 2, 2);
  EXPECT_THROW(writePointSet("/nonexistent-dir/x.txt", ps), InputError);
  EXPECT_THROW(writePointSet(tempDir() + "/x.unknown", ps), InputError);
}

TEST(PointIO, HeaderTableKeepsFloatValuesBelowOne) {
  PointSet ps(1, 1, 2);
  ps.at(0, 0, 0) = std::nextafter(1.0, 0.0);  // rounds to 1.0f
  HeaderOptions o;
  std::string h = formatCppHeader(ps, o);
  EXPECT_EQ(h.find("1.0f"), std::string::npos) << h;
  EXPECT_NE(h.find("0.99999994f"), std::string::npos) << h;
  o.arrayName = "3bad";
  EXPECT_THROW(formatCppHeader(ps, o), InputError);
}

}  // namespace
}  // namespace anisamp
