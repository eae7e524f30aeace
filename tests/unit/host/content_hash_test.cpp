// The content hash is FNV-1a 64 (published test vectors), the same in one piece or
// fed in parts, and the hex form the cache names files by.
#include <gambench/content_hash.hpp>

#include <gtest/gtest.h>

namespace gambench {
namespace {

TEST(ContentHash, MatchesTheFnv1aTestVectors) {
  EXPECT_EQ(fnv1a(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a("foobar"), 0x85944171f73967e8ULL);
}

TEST(ContentHash, PartsHashAsTheWholeAndPrintAsSixteenHexDigits) {
  EXPECT_EQ(Fnv1a().update("foo").update("bar").value(), fnv1a("foobar"));
  EXPECT_EQ(Fnv1a().update("foobar").hex(), "85944171f73967e8");
  EXPECT_EQ(Fnv1a().hex(), "cbf29ce484222325");
}

}  // namespace
}  // namespace gambench
