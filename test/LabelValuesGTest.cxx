// Labels as users give them (--labels, Python's labels=): every value of every integer label
// type, uint64 above 2^63 - 1 and int64 down to -2^63 included, parsed and converted exactly,
// and refused where the map's type cannot hold them.
#include "dgiInputError.h"
#include "dgiInterpolationRequest.h"
#include "dgiText.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace
{
template <typename T>
std::vector<T>
Of(const std::string & text)
{
  return dgi::LabelsOfType<T>(dgi::ParseLabelList(text, "--labels"), "--labels", "this image's pixel type");
}
} // namespace

TEST(LabelValues, EveryValueOfEveryIntegerType)
{
  EXPECT_EQ(Of<std::uint64_t>("18446744073709551615, 9223372036854775813"),
            (std::vector<std::uint64_t>{ std::numeric_limits<std::uint64_t>::max(), (1ull << 63) + 5 }));
  EXPECT_EQ(Of<std::int64_t>("-9223372036854775808,9223372036854775807"),
            (std::vector<std::int64_t>{ std::numeric_limits<std::int64_t>::lowest(),
                                        std::numeric_limits<std::int64_t>::max() }));
  EXPECT_EQ(Of<std::int8_t>("-128,127,+5"), (std::vector<std::int8_t>{ -128, 127, 5 }));
  EXPECT_EQ(Of<std::uint8_t>("255"), (std::vector<std::uint8_t>{ 255 }));
  EXPECT_EQ(Of<int>("-2147483648"), (std::vector<int>{ std::numeric_limits<int>::lowest() }));
}

TEST(LabelValues, RefusedWhereTheTypeCannotHoldThem)
{
  for (const auto & [text, part] :
       std::vector<std::pair<std::string, std::string>>{ { "256", "label 256 cannot occur" },
                                                         { "-1", "label -1 cannot occur" },
                                                         { "0", "label 0 is the background" },
                                                         { "18446744073709551616", "is not one" },
                                                         { "-9223372036854775809", "is not one" },
                                                         { "1,,2", "got '1,,2'" },
                                                         { "1,", "got '1,'" },
                                                         { "x", "'x' is not one" },
                                                         { "- 1", "is not one" } })
  {
    try
    {
      Of<std::uint8_t>(text);
      ADD_FAILURE() << text << " was accepted";
    }
    catch (const dgi::InputError & e)
    {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << text << ": " << e.what();
    }
  }
  EXPECT_THROW(Of<std::int64_t>("9223372036854775808"), dgi::InputError);
  EXPECT_THROW(Of<std::uint64_t>("-1"), dgi::InputError);
}
