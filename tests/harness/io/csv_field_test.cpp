#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "geoloc/harness/io/csv_table.h"

namespace geoloc::harness::csv {
namespace {

TEST(CsvField, PlainTextIsAsItIs) {
  for (const std::string s : {"", "goi", "not_detected", "frame 0001.png", "a#b", "x y"}) {
    EXPECT_EQ(Field(s), s);
  }
}

// RFC 4180, 2.6 and 2.7: a comma, a quote, a CR or an LF quotes the field,
// and a quote inside is doubled.
TEST(CsvField, RfcSpecialsAreQuotedWithQuotesDoubled) {
  EXPECT_EQ(Field("a,b"), "\"a,b\"");
  EXPECT_EQ(Field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(Field("\""), "\"\"\"\"");
  EXPECT_EQ(Field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(Field("cr\r"), "\"cr\r\"");
}

// What the reader would trim or skip is quoted too.
TEST(CsvField, WhatTheReaderAltersIsQuoted) {
  EXPECT_EQ(Field(" lead"), "\" lead\"");
  EXPECT_EQ(Field("trail\t"), "\"trail\t\"");
  EXPECT_EQ(Field("#comment"), "\"#comment\"");
}

// Every field the writer makes (but for line breaks, which the reader does
// not take inside a field) reads back to its text, first column included.
TEST(CsvField, ParseReadsEveryFieldBack) {
  const std::vector<std::string> texts = {"",       "plain", "a,b",    "\"q\"", " lead",
                                          "trail ", "#hash", "x\"y,z", "\t"};
  std::string file = "first,second\n";
  for (const std::string& t : texts) file += Field(t) + "," + Field(t) + "\n";
  const Table table = Parse(file, "t.csv", 100, "test table");
  ASSERT_EQ(table.rows.size(), texts.size());
  for (size_t i = 0; i < texts.size(); ++i) {
    EXPECT_EQ(table.rows[i].cells[0].text, texts[i]) << i;
    EXPECT_EQ(table.rows[i].cells[1].text, texts[i]) << i;
  }
}

}  // namespace
}  // namespace geoloc::harness::csv
