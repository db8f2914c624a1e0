// The bridge's binary messages (PROTOCOL.md): MessageBuilder and parse_message agree on the
// arrays (values, counts, types), every array starts on a 4-byte boundary counted from the
// start of the message, the header length is a multiple of 4 and the header comes back as
// written; malformed bytes are refused naming the byte offset, and array references outside
// the message or of another type throw MessageError.
#include <viewer/message.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace {

using msk::viewer::Array;
using msk::viewer::MessageBuilder;
using msk::viewer::MessageError;
using msk::viewer::parse_message;
using msk::viewer::ParsedMessage;
using nlohmann::json;

std::span<const std::byte> bytes_of(const std::string& s) { return std::as_bytes(std::span(s.data(), s.size())); }

uint32_t u32_at(const std::string& s, size_t at) {
  uint32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

void put_u32(std::string& s, size_t at, uint32_t v) { std::memcpy(s.data() + at, &v, 4); }

/// Checks that parse_message(`bytes`) throws a MessageError whose text starts with `prefix`.
void expect_refused(const std::string& bytes, const std::string& prefix) {
  try {
    parse_message(bytes_of(bytes));
    ADD_FAILURE() << "accepted; expected an error starting with '" << prefix << "'";
  } catch (const MessageError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
  }
}

/// Checks the layout every message has: prefix, header length a multiple of 4, and every
/// array reference in `node` aligned and inside the array area.
void expect_layout(const std::string& msg, const json& node) {
  const uint32_t header_length = u32_at(msg, 8);
  if (node.is_object() && node.contains("offset") && node.contains("count") && node.contains("type")) {
    const auto offset = node["offset"].get<uint64_t>();
    EXPECT_EQ(offset % 4, 0u) << node.dump();
    EXPECT_GE(offset, 12u + header_length) << node.dump();
    EXPECT_LE(offset, msg.size()) << node.dump();
    return;
  }
  if (node.is_structured())
    for (const auto& child : node) expect_layout(msg, child);
}

/// A builder's message of `arrays` (which must outlive the call) under `header`, where
/// header["arrays"][i] is the reference of arrays[i].
std::string build(const std::vector<Array>& arrays, json header = json::object()) {
  MessageBuilder builder;
  json refs = json::array();
  for (const auto& a : arrays) refs.push_back(builder.add(a));
  header["arrays"] = refs;
  return builder.finish(header);
}

TEST(viewer_message, RoundTripOfEveryArrayType) {
  const std::vector<float> f = {1.5f, -2.25f, 3e-7f, std::numeric_limits<float>::max(), 0.f};
  const std::vector<double> d = {0.1, -1e10, 42.0};
  const std::vector<uint32_t> u = {0, 1, 0xffffffffu, 123456789u, 7, 8, 9};
  const std::vector<bool> b = {true, false, true};  // 3 bytes: the next array must be realigned
  const std::vector<float> after = {9.f, 8.f};
  const std::vector<Array> arrays = {msk::viewer::float_array(f),     msk::viewer::flag_array(b),
                                     msk::viewer::float_array(d),     msk::viewer::index_array(u),
                                     msk::viewer::flag_array({true}), msk::viewer::float_array(after)};
  const json header = {{"type", "test"}, {"name", "round \"trip\" \u00e9"}, {"n", 17}, {"nested", {{"x", {1, 2, 3}}}}};
  const std::string msg = build(arrays, header);

  ASSERT_GE(msg.size(), 12u);
  EXPECT_EQ(msg.substr(0, 4), "MSKV");
  EXPECT_EQ(u32_at(msg, 4), msk::viewer::protocol_version);
  EXPECT_EQ(u32_at(msg, 8) % 4, 0u);

  const ParsedMessage m = parse_message(bytes_of(msg));
  EXPECT_EQ(m.bytes.size(), msg.size());
  EXPECT_EQ(m.header["type"], "test");
  EXPECT_EQ(m.header["name"], header["name"]);
  EXPECT_EQ(m.header["n"], 17);
  EXPECT_EQ(m.header["nested"], header["nested"]);
  const auto& refs = m.header["arrays"];
  ASSERT_EQ(refs.size(), arrays.size());
  expect_layout(msg, m.header);

  EXPECT_EQ(refs[0]["type"], "f32");
  EXPECT_EQ(refs[0]["count"], f.size());
  EXPECT_EQ(m.floats(refs[0]), f);
  EXPECT_EQ(refs[1]["type"], "u8");
  EXPECT_EQ(refs[1]["count"], 3);
  EXPECT_EQ(m.flags(refs[1]), (std::vector<uint8_t>{1, 0, 1}));
  EXPECT_EQ(refs[2]["type"], "f32");
  const auto narrowed = m.floats(refs[2]);
  ASSERT_EQ(narrowed.size(), d.size());
  for (size_t i = 0; i < d.size(); ++i) EXPECT_EQ(narrowed[i], static_cast<float>(d[i])) << i;
  EXPECT_EQ(refs[3]["type"], "u32");
  EXPECT_EQ(m.indices(refs[3]), u);
  EXPECT_EQ(m.flags(refs[4]), (std::vector<uint8_t>{1}));
  EXPECT_EQ(m.floats(refs[5]), after);
  // The arrays follow one another in order, each on the next 4-byte boundary.
  const auto off = [&](size_t i) { return refs[i]["offset"].get<uint64_t>(); };
  EXPECT_EQ(off(0), 12u + u32_at(msg, 8));
  EXPECT_EQ(off(1), off(0) + 4 * f.size());
  EXPECT_EQ(off(2), off(1) + 4);
  EXPECT_EQ(off(3), off(2) + 4 * d.size());
  EXPECT_EQ(off(4), off(3) + 4 * u.size());
  EXPECT_EQ(off(5), off(4) + 4);
  EXPECT_EQ(msg.size(), off(5) + 4 * after.size());
  // The bytes at an offset are the array's, as a JavaScript typed array would read them.
  float first;
  std::memcpy(&first, msg.data() + off(0), 4);
  EXPECT_EQ(first, f[0]);
}

TEST(viewer_message, HeaderIsPaddedWithSpaces) {
  // Headers of every length modulo 4 come out padded to a multiple of 4 and parse back.
  for (int extra = 0; extra < 8; ++extra) {
    const std::vector<Array> arrays = {msk::viewer::float_array(std::vector<float>{1.f})};
    const std::string msg = build(arrays, {{"pad", std::string(static_cast<size_t>(extra), 'x')}});
    const uint32_t length = u32_at(msg, 8);
    EXPECT_EQ(length % 4, 0u) << extra;
    const std::string text = msg.substr(12, length);
    const auto end = text.find_last_not_of(' ');
    ASSERT_NE(end, std::string::npos);
    EXPECT_EQ(text[end], '}') << "only spaces after the JSON";
    EXPECT_LT(length - end - 1, 4u) << "at most 3 bytes of padding";
    const auto m = parse_message(bytes_of(msg));
    EXPECT_EQ(m.header["pad"], std::string(static_cast<size_t>(extra), 'x'));
    EXPECT_EQ(m.floats(m.header["arrays"][0]), std::vector<float>{1.f});
  }
}

TEST(viewer_message, EmptyArrays) {
  const std::vector<Array> arrays = {msk::viewer::float_array(std::vector<float>{}),
                                     msk::viewer::index_array(std::vector<uint32_t>{}), msk::viewer::flag_array({}),
                                     msk::viewer::float_array(std::vector<float>{5.f})};
  const std::string msg = build(arrays);
  const auto m = parse_message(bytes_of(msg));
  const auto& refs = m.header["arrays"];
  ASSERT_EQ(refs.size(), 4u);
  EXPECT_EQ(refs[0]["count"], 0);
  EXPECT_TRUE(m.floats(refs[0]).empty());
  EXPECT_TRUE(m.indices(refs[1]).empty());
  EXPECT_TRUE(m.flags(refs[2]).empty());
  EXPECT_EQ(m.floats(refs[3]), std::vector<float>{5.f});
  expect_layout(msg, m.header);
  EXPECT_EQ(msg.size(), 12u + u32_at(msg, 8) + 4u) << "empty arrays take no room";
}

TEST(viewer_message, NoArraysAtAll) {
  MessageBuilder builder;
  const std::string msg = builder.finish({{"type", "hello"}});
  EXPECT_EQ(msg.size(), 12u + u32_at(msg, 8));
  EXPECT_EQ(parse_message(bytes_of(msg)).header, (json{{"type", "hello"}}));
}

TEST(viewer_message, ManyArraysGrowTheHeaderPastDigitBoundaries) {
  // Thousands of references: the offsets, written into the header, make it longer, which
  // moves the array area; every offset must still name its own array.
  for (const size_t n : {1u, 9u, 10u, 99u, 100u, 333u, 1000u, 2500u}) {
    std::vector<Array> arrays;
    arrays.reserve(n);
    for (size_t i = 0; i < n; ++i) {
      std::vector<float> v(i % 7, static_cast<float>(i));
      arrays.push_back(i % 3 == 2 ? msk::viewer::flag_array(std::vector<bool>(i % 5, true))
                                  : msk::viewer::float_array(v));
    }
    const std::string msg = build(arrays);
    const auto m = parse_message(bytes_of(msg));
    const auto& refs = m.header["arrays"];
    ASSERT_EQ(refs.size(), n);
    expect_layout(msg, m.header);
    for (size_t i = 0; i < n; ++i) {
      SCOPED_TRACE(std::to_string(n) + " arrays, array " + std::to_string(i));
      if (i % 3 == 2) {
        ASSERT_EQ(m.flags(refs[i]), std::vector<uint8_t>(i % 5, 1));
      } else {
        ASSERT_EQ(m.floats(refs[i]), std::vector<float>(i % 7, static_cast<float>(i)));
      }
    }
  }
}

TEST(viewer_message, ShortMessage) {
  for (size_t n : {0u, 1u, 4u, 11u}) expect_refused(std::string("MSKV\x01\0\0\0\0\0\0\0", n), "byte 0");
}

TEST(viewer_message, BadMagic) {
  std::string msg = build({});
  msg[3] = 'X';
  expect_refused(msg, "byte 0");
}

TEST(viewer_message, WrongVersion) {
  std::string msg = build({});
  for (uint32_t v : {0u, 2u, 0x01000000u}) {
    put_u32(msg, 4, v);
    expect_refused(msg, "byte 4");
  }
}

TEST(viewer_message, HeaderLengthBeyondTheMessage) {
  const std::vector<Array> arrays = {msk::viewer::float_array(std::vector<float>{1.f, 2.f})};
  std::string msg = build(arrays);
  const auto rest = static_cast<uint32_t>(msg.size() - 12);
  for (uint32_t length : {rest + 4, rest + 1000, 0xfffffffcu}) {
    put_u32(msg, 8, length);
    expect_refused(msg, "byte 8");
  }
  // Not a multiple of 4 either.
  put_u32(msg, 8, 2);
  expect_refused(msg, "byte 8");
  // The whole rest of the message as header is a valid length (a message of no arrays), but
  // the header then runs into the float bytes: refused for its content, not its length.
  put_u32(msg, 8, rest);
  try {
    parse_message(bytes_of(msg));
    ADD_FAILURE() << "a header running into the array area was taken";
  } catch (const MessageError& e) {
    EXPECT_NE(std::string(e.what()).rfind("byte 8", 0), 0u) << e.what();
  }
}

TEST(viewer_message, NulInTheHeaderIsRefused) {
  // The JSON parser stops at a NUL as at the end of its input: what follows must not be
  // taken as padding. The error names the NUL's byte offset.
  std::string msg = "MSKV";
  msg.append("\x01\0\0\0", 4);
  msg.append("\x0c\0\0\0", 4);
  msg.append(std::string("{\"a\":1}\0xyz ", 12));
  ASSERT_EQ(msg.size(), 24u);
  expect_refused(msg, "byte 19");
  // Without the NUL (spaces instead) the same header is fine.
  msg[19] = ' ';
  expect_refused(msg, "byte 12");  // "xyz" is garbage after the JSON
  std::memset(msg.data() + 19, ' ', 4);
  EXPECT_EQ(parse_message(bytes_of(msg)).header, (json{{"a", 1}}));
}

TEST(viewer_message, InvalidUtf8InTheHeaderIsReplacedNotThrown) {
  // Names come from the bus unchecked; a message must still be written (the bad bytes
  // replaced by U+FFFD) and parse back.
  const std::vector<float> v = {1.f};
  const auto a = msk::viewer::float_array(v);
  MessageBuilder builder;
  std::string msg;
  ASSERT_NO_THROW(msg = builder.finish({{"name", "hip\xff\xfe_r"}, {"arr", builder.add(a)}}));
  const auto m = parse_message(bytes_of(msg));
  EXPECT_EQ(m.header["name"], "hip\xef\xbf\xbd\xef\xbf\xbd_r");
  EXPECT_EQ(m.floats(m.header["arr"]), v);
}

TEST(viewer_message, HeaderNotJson) {
  std::string msg = build({}, {{"k", "vvvvvvvv"}});
  const uint32_t length = u32_at(msg, 8);
  std::string broken = msg;
  broken[12] = '[';  // "{" -> "[": no longer valid JSON
  expect_refused(broken, "byte 12");
  broken = msg;
  std::memset(broken.data() + 12, ' ', length);  // only padding
  expect_refused(broken, "byte 12");
  // Valid JSON, but not an object.
  std::string array_header = "MSKV";
  array_header.append("\x01\0\0\0", 4);
  array_header.append("\x04\0\0\0", 4);
  array_header.append("[1] ");
  expect_refused(array_header, "byte 12");
  // Zero-length header.
  std::string empty = "MSKV";
  empty.append("\x01\0\0\0\0\0\0\0", 8);
  expect_refused(empty, "byte 12");
}

TEST(viewer_message, ReferencesOutsideTheMessageOrOfAnotherType) {
  const std::vector<float> f = {1, 2, 3, 4};
  const std::vector<uint32_t> u = {5, 6};
  const std::vector<Array> arrays = {msk::viewer::float_array(f), msk::viewer::index_array(u),
                                     msk::viewer::flag_array({true, false})};
  const std::string msg = build(arrays);
  const auto m = parse_message(bytes_of(msg));
  const auto& refs = m.header["arrays"];
  ASSERT_EQ(m.floats(refs[0]), f);

  // Wrong type.
  EXPECT_THROW(m.indices(refs[0]), MessageError);
  EXPECT_THROW(m.flags(refs[0]), MessageError);
  EXPECT_THROW(m.floats(refs[1]), MessageError);
  EXPECT_THROW(m.floats(refs[2]), MessageError);
  EXPECT_THROW(m.indices(refs[2]), MessageError);

  const auto size = static_cast<uint64_t>(msg.size());
  // References as a parsed header has them (non-negative integers are unsigned).
  const auto ref = [](uint64_t offset, uint64_t count, const std::string& type) {
    return json::parse("{\"offset\": " + std::to_string(offset) + ", \"count\": " + std::to_string(count) +
                       ", \"type\": \"" + type + "\"}");
  };
  const auto first = refs[0]["offset"].get<uint64_t>();
  ASSERT_EQ(m.floats(ref(first, f.size(), "f32")), f) << "the same reference, parsed";
  // Outside the message: past its end, running over its end, counts that overflow.
  EXPECT_THROW(m.floats(ref(size + 4, 0, "f32")), MessageError);
  EXPECT_THROW(m.floats(ref(size - 8, 3, "f32")), MessageError);
  EXPECT_THROW(m.floats(ref(first, f.size() + 100, "f32")), MessageError);
  EXPECT_THROW(m.floats(ref(4, std::numeric_limits<uint64_t>::max(), "f32")), MessageError);
  EXPECT_THROW(m.floats(ref(4, std::numeric_limits<uint64_t>::max() / 4 + 1, "f32")), MessageError);
  EXPECT_THROW(m.indices(ref(4, std::numeric_limits<uint64_t>::max() / 4 + 1, "u32")), MessageError);
  EXPECT_THROW(m.flags(ref(size + 1, 0, "u8")), MessageError);
  EXPECT_THROW(m.flags(ref(size - 1, 2, "u8")), MessageError);
  EXPECT_THROW(m.floats(ref(std::numeric_limits<uint64_t>::max() - 3, 1, "f32")), MessageError);
  // Exactly up to the end is fine.
  EXPECT_EQ(m.flags(ref(size - 1, 1, "u8")).size(), 1u);
  EXPECT_TRUE(m.floats(ref(size, 0, "f32")).empty());
  EXPECT_EQ(m.floats(ref(size - 4, 1, "f32")).size(), 1u);
  // Misaligned f32 / u32.
  EXPECT_THROW(m.floats(ref(first + 2, 1, "f32")), MessageError);
  EXPECT_THROW(m.indices(ref(refs[1]["offset"].get<uint64_t>() + 1, 1, "u32")), MessageError);
  // Malformed references.
  for (const char* text :
       {R"({})", R"([1, 2, 3])", R"(12)", R"({"offset": -4, "count": 1, "type": "f32"})",
        R"({"offset": 16, "count": -1, "type": "f32"})", R"({"offset": 16.5, "count": 1, "type": "f32"})",
        R"({"offset": "16", "count": 1, "type": "f32"})", R"({"offset": 16, "count": 1, "type": 3})",
        R"({"offset": 16, "count": 1, "type": "f64"})", R"({"offset": 16, "count": 1})",
        R"({"offset": 16, "type": "f32"})", R"({"count": 1, "type": "f32"})"}) {
    EXPECT_THROW(m.floats(json::parse(text)), MessageError) << text;
    EXPECT_THROW(m.indices(json::parse(text)), MessageError) << text;
    EXPECT_THROW(m.flags(json::parse(text)), MessageError) << text;
  }
}

TEST(viewer_message, TypeNames) {
  EXPECT_STREQ(msk::viewer::to_string(msk::viewer::ArrayType::f32), "f32");
  EXPECT_STREQ(msk::viewer::to_string(msk::viewer::ArrayType::u32), "u32");
  EXPECT_STREQ(msk::viewer::to_string(msk::viewer::ArrayType::u8), "u8");
}

}  // namespace
