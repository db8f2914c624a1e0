// Malformed .nms inputs, generated from the LHDL project and from small synthetic MSF
// documents: each must throw ParseError naming the file and the XML line, never crash.
#include <io/nms.hpp>

#include "model_test_support.hpp"

#include <gtest/gtest.h>

namespace msk::io {
namespace {

using model_test::bytes_of;
using model_test::expect_parse_error;
using model_test::line_at;
using model_test::replace_first;

constexpr const char* kName = "corpus.nms";

const model_test::MalformedCorpus kCorpus([](std::span<const std::byte> b, const std::string& n) { (void)parse_nms(b, n); },
                                         kName);

void expect_error_at(const std::string& text, uint64_t line, const char* contains = nullptr) {
  kCorpus.expect_error_at(text, line, contains);
}

class NmsMalformedLhdl : public model_test::DatasetText {
 protected:
  NmsMalformedLhdl() : DatasetText("lhdl-hip/_LHDL_hip_r_dataset.nms") {}
};

TEST_F(NmsMalformedLhdl, Truncated) {
  for (const std::size_t keep : {std::size_t{10}, text_.size() / 4, text_.size() / 2, text_.size() - 20}) {
    const std::string cut = text_.substr(0, keep);
    expect_parse_error([&] { (void)parse_nms(bytes_of(cut), kName); }, kName);
  }
}

TEST_F(NmsMalformedLhdl, BadMatrices) {
  const std::string hjc = "<Matrix TimeStamp=\"0\">1 0 0 143.478 \n0 1 0 243.439 \n0 0 1 -432.6695 \n0 0 0 1 \n</Matrix>";
  uint64_t line = 0;
  std::string t = replace_first(text_, hjc, "<Matrix TimeStamp=\"0\">1 0 0 143.478 0 1 0 243.439 0 0 1 -432.6695 0 0 0</Matrix>", &line);
  expect_error_at(t, line, "expected 16 numbers, found 15");
  t = replace_first(text_, hjc, "<Matrix TimeStamp=\"0\">1 0 0 nan 0 1 0 0 0 0 1 0 0 0 0 1</Matrix>", &line);
  expect_error_at(t, line, "non-finite");
  t = replace_first(text_, hjc, "<Matrix TimeStamp=\"0\">1 0 0 x 0 1 0 0 0 0 1 0 0 0 0 1</Matrix>", &line);
  expect_error_at(t, line, "not a number");
  t = replace_first(text_, hjc, "<Matrix TimeStamp=\"0\">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 1</Matrix>", &line);
  expect_error_at(t, line, "found 17");
  t = replace_first(text_, "<Matrix TimeStamp=\"0\">", "<Matrix TimeStamp=\"zero\">", &line);
  expect_error_at(t, line, "not a number");
}

TEST_F(NmsMalformedLhdl, BadNodesTagsAndCounts) {
  uint64_t line = 0;
  std::string t = replace_first(text_, R"(Name="HJC" Type="albaVMELandmark")", R"(Type="albaVMELandmark")", &line);
  expect_error_at(t, line, "missing attribute Name");
  t = replace_first(text_, "Id=\"1301\"", "Id=\"13x1\"", &line);
  expect_error_at(t, line, "not an integer");
  t = replace_first(text_, "<TC>245719.1866853262</TC>", "<TC>inf</TC>", &line);
  expect_error_at(t, line, "non-finite");
  t = replace_first(text_, R"(<TItem Mult="1" Name="SURFACE_MASS")", R"(<TItem Mult="2" Name="SURFACE_MASS")", &line);
  expect_error_at(t, line, "Mult is 2");
  t = replace_first(text_, "<Children NumberOfItems=\"4\">", "<Children NumberOfItems=\"5\">", &line);
  expect_error_at(t, line, "NumberOfItems is 5");
  t = replace_first(text_, "<Id>523</Id>", "<Id>five</Id>", &line);
  expect_error_at(t, line, "not an integer");
  t = replace_first(text_, "</Children>", "</Kinder>", &line);
  expect_parse_error([&] { (void)parse_nms(bytes_of(t), kName); }, kName);
}

TEST(NmsMalformed, SyntheticDocuments) {
  expect_error_at("<NotMsf/>", 1, "not an MSF document");
  expect_error_at("<MSF Version=\"2.2\">\n</MSF>", 1, "missing <Root>");
  expect_error_at("", 1);
  expect_error_at("<MSF>\n<Root Name=\"root\" Id=\"-1\"/></MSF>", 2, "missing attribute Type");
  expect_error_at("<MSF><Root Name=\"r\" Type=\"albaVMERoot\" Id=\"-1\">\n<Transform>1 0 0 0</Transform></Root></MSF>", 2,
                  "expected 16");
  expect_error_at(R"(<MSF><Root Name="r" Type="albaVMERoot" Id="99999999999999999999"/></MSF>)", 1, "not an integer");
  expect_error_at("<MSF><Root Name=\"r\" Type=\"t\" Id=\"1\"><Links NumberOfLinks=\"1\">\n<Link Name=\"x\"/></Links></Root></MSF>",
                  2, "missing attribute NodeId");
  std::string deep = R"(<MSF><Root Name="r" Type="t" Id="0">)";
  for (int i = 0; i < 3000; ++i) deep += R"(<Children><Node Name="n" Type="t" Id="1">)";
  expect_parse_error([&] { (void)parse_nms(bytes_of(deep), kName); }, kName);
  std::string nested = R"(<MSF><Root Name="r" Type="t" Id="0">)";
  for (int i = 0; i < 40; ++i) nested += R"(<Children><Node Name="n" Type="t" Id="1">)";
  for (int i = 0; i < 40; ++i) nested += "</Node></Children>";
  nested += "</Root></MSF>";
  EXPECT_NO_THROW((void)parse_nms(bytes_of(nested), kName));
}

}  // namespace
}  // namespace msk::io
