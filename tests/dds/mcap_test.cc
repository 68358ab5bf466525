// The MCAP writer and reader (client_cli/mcap.h) against the specification:
// byte layout of the records, CRC32 against its standard check value, round
// trips across several chunks, and damaged files rejected with a reason.
// (The official TypeScript reader reads `coilsim record` files in
// mcap_ts_test.sh.)
#include "mcap.h"

#include <unistd.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

namespace coilsim::cli {
namespace {

std::string Scratch(const std::string& tag) {
  return ::testing::TempDir() + "/mcap_" + tag + "_" + std::to_string(getpid()) + ".mcap";
}

std::vector<uint8_t> ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void WriteAll(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

uint64_t U64At(const std::vector<uint8_t>& b, size_t at) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(b[at + i]) << (8 * i);
  return v;
}

TEST(Mcap, Crc32MatchesTheStandardCheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(Crc32(reinterpret_cast<const uint8_t*>(text), 9), 0xCBF43926u);  // IEEE 802.3 check value
  // Incremental use gives the same value.
  EXPECT_EQ(Crc32(reinterpret_cast<const uint8_t*>(text) + 4, 5, Crc32(reinterpret_cast<const uint8_t*>(text), 4)),
            0xCBF43926u);
}

// Writes `n` messages on two channels, with chunks small enough to need several.
std::string WriteSample(const std::string& tag, int n, size_t chunk_bytes) {
  const std::string path = Scratch(tag);
  McapWriter writer;
  std::string error;
  EXPECT_TRUE(writer.Open(path, "", "coilsim test", &error, chunk_bytes)) << error;
  const uint16_t schema = writer.AddSchema("pkg::A", "omgidl", "struct A { double x; };");
  const uint16_t a = writer.AddChannel(schema, "topic/a", "cdr", {{"k", "v"}});
  const uint16_t b = writer.AddChannel(schema, "topic/b", "cdr");
  for (int i = 0; i < n; ++i) {
    std::vector<uint8_t> data(static_cast<size_t>(10 + i % 7), static_cast<uint8_t>(i));
    writer.Write(i % 3 == 0 ? b : a, static_cast<uint32_t>(i), 1000 + 10 * static_cast<uint64_t>(i),
                 999 + 10 * static_cast<uint64_t>(i), data.data(), data.size());
  }
  EXPECT_TRUE(writer.Close(&error)) << error;
  return path;
}

TEST(Mcap, FileLayoutFollowsTheSpecification) {
  const std::string path = WriteSample("layout", 50, 256);
  const std::vector<uint8_t> b = ReadAll(path);
  const uint8_t magic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
  ASSERT_GT(b.size(), 100u);
  EXPECT_EQ(std::memcmp(b.data(), magic, 8), 0);
  EXPECT_EQ(std::memcmp(b.data() + b.size() - 8, magic, 8), 0);
  EXPECT_EQ(b[8], 0x01);  // Header first
  const size_t footer = b.size() - 8 - 29;
  EXPECT_EQ(b[footer], 0x02);  // Footer last, content length 20
  EXPECT_EQ(U64At(b, footer + 1), 20u);
  const uint64_t summary_start = U64At(b, footer + 9);
  const uint64_t summary_offset_start = U64At(b, footer + 17);
  ASSERT_GT(summary_start, 0u);
  ASSERT_GT(summary_offset_start, summary_start);
  EXPECT_EQ(b[summary_start], 0x03);  // the summary starts with the Schema group
  EXPECT_EQ(b[summary_offset_start], 0x0E);  // Summary Offset records
  EXPECT_EQ(b[summary_start - 1 - 8 - 4], 0x0F);  // Data End (4-byte content) just before the summary
  // Summary CRC: from the summary start through summary_offset_start in the footer.
  uint32_t crc = 0;
  for (int i = 0; i < 4; ++i) crc |= static_cast<uint32_t>(b[footer + 25 + i]) << (8 * i);
  EXPECT_EQ(Crc32(b.data() + summary_start, footer + 25 - summary_start), crc);
  std::remove(path.c_str());
}

TEST(Mcap, RoundTripAcrossChunksWithStatisticsAndIndexes) {
  const int n = 200;
  const std::string path = WriteSample("roundtrip", n, 256);
  McapReader reader;
  std::string error;
  ASSERT_TRUE(reader.Open(path, &error)) << error;
  EXPECT_EQ(reader.library(), "coilsim test");
  ASSERT_EQ(reader.channels().size(), 2u);
  EXPECT_EQ(reader.channels().at(1).topic, "topic/a");
  EXPECT_EQ(reader.channels().at(1).metadata.at("k"), "v");
  EXPECT_EQ(reader.schemas().at(1).encoding, "omgidl");
  ASSERT_TRUE(reader.has_statistics());
  EXPECT_EQ(reader.statistics().message_count, static_cast<uint64_t>(n));
  EXPECT_EQ(reader.statistics().channel_message_counts.at(2), 67u);  // i % 3 == 0 for i < 200
  EXPECT_EQ(reader.statistics().channel_message_counts.at(1), 133u);
  EXPECT_GT(reader.statistics().chunk_count, 5u);
  EXPECT_EQ(reader.chunk_indexes().size(), reader.statistics().chunk_count);
  EXPECT_EQ(reader.statistics().message_start_time_ns, 1000u);
  EXPECT_EQ(reader.statistics().message_end_time_ns, 1000u + 10u * (n - 1));
  int i = 0;
  ASSERT_TRUE(reader.ReadMessages(
      [&](const McapMessage& m) {
        EXPECT_EQ(m.sequence, static_cast<uint32_t>(i));
        EXPECT_EQ(m.channel_id, i % 3 == 0 ? 2 : 1);
        EXPECT_EQ(m.log_time_ns, 1000u + 10u * i);
        EXPECT_EQ(m.publish_time_ns, 999u + 10u * i);
        ASSERT_EQ(m.size, static_cast<size_t>(10 + i % 7));
        EXPECT_EQ(m.data[0], static_cast<uint8_t>(i));
        ++i;
      },
      &error))
      << error;
  EXPECT_EQ(i, n);
  // Each chunk index points at a Chunk record (opcode 0x06) and at Message Index records (0x07).
  const std::vector<uint8_t> b = ReadAll(path);
  for (const auto& ci : reader.chunk_indexes()) {
    EXPECT_EQ(b[ci.chunk_start_offset], 0x06);
    for (const auto& [channel, offset] : ci.message_index_offsets) EXPECT_EQ(b[offset], 0x07) << channel;
  }
  std::remove(path.c_str());
}

TEST(Mcap, DamagedFilesAreRejectedWithAReason) {
  const std::string path = WriteSample("damaged", 40, 128);
  const std::vector<uint8_t> good = ReadAll(path);
  McapReader reader;
  std::string error;
  // A flipped byte inside the first chunk's messages.
  std::vector<uint8_t> bad = good;
  bad[200] ^= 0xFF;
  WriteAll(path, bad);
  McapReader flipped;
  const bool opened = flipped.Open(path, &error);
  if (opened) {
    EXPECT_FALSE(flipped.ReadMessages([](const McapMessage&) {}, &error));
  }
  EXPECT_NE(error.find("CRC"), std::string::npos) << error;
  // Cut short (a recorder killed before closing).
  WriteAll(path, std::vector<uint8_t>(good.begin(), good.begin() + static_cast<long>(good.size() / 2)));
  EXPECT_FALSE(reader.Open(path, &error));
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
  // Not an MCAP file at all.
  WriteAll(path, std::vector<uint8_t>(100, 'x'));
  EXPECT_FALSE(reader.Open(path, &error));
  EXPECT_NE(error.find("not an MCAP"), std::string::npos) << error;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace coilsim::cli
