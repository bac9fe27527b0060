#include "geoloc/util/text.h"

#include <gtest/gtest.h>

#include <string>

namespace geoloc::util {
namespace {

TEST(Trim, RemovesLeadingAndTrailingSpacesAndTabsOnly) {
  EXPECT_EQ(Trim("  a b\t"), "a b");
  EXPECT_EQ(Trim("\t \t"), "");
  EXPECT_EQ(Trim(""), "");
  EXPECT_EQ(Trim("x"), "x");
  EXPECT_EQ(Trim("\na\n"), "\na\n");  // line breaks are content, not padding
}

TEST(XmlEscape, EscapesTheFiveAndDropsControlCharacters) {
  EXPECT_EQ(XmlEscape("a&b<c>d\"e'f"), "a&amp;b&lt;c&gt;d&quot;e&apos;f");
  EXPECT_EQ(XmlEscape(std::string("x\x01y\tz")), "x?y\tz");
  EXPECT_EQ(XmlEscape("l1\r\nl2"), "l1\r\nl2");
  EXPECT_EQ(XmlEscape("caf\xc3\xa9"), "caf\xc3\xa9");  // UTF-8 passes through
}

}  // namespace
}  // namespace geoloc::util
