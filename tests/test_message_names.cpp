// rename_in_message (message_names.hpp): how the command line and Python turn the library's field
// names into their own spelling.

#include <lpvbox/message_names.hpp>

#include <gtest/gtest.h>

#include <array>

namespace lpvbox {
namespace {

constexpr std::array<FrontEndName, 3> kNames{{
    {"PredictionOptions::split", "--split"},
    {"PredictionOptions::method", "--method"},
    {"HighwayPredictionOptions::method", "--predictor"},
}};

TEST(RenameInMessage, ReplacesEveryWholeName) {
  EXPECT_EQ(rename_in_message("PredictionOptions::split: expected an integer >= 1, got 0; lower "
                              "PredictionOptions::split or use PredictionOptions::method novel",
                              kNames),
            "--split: expected an integer >= 1, got 0; lower --split or use --method novel");
  EXPECT_EQ(rename_in_message("use HighwayPredictionOptions::method novel", kNames),
            "use --predictor novel");
}

TEST(RenameInMessage, LeavesLongerNamesAndOtherTextAlone) {
  // Not the tail of another struct's field, nor the head of a longer field or qualified name.
  EXPECT_EQ(rename_in_message("OtherPredictionOptions::split x::PredictionOptions::split "
                              "PredictionOptions::splits PredictionOptions::split::x",
                              kNames),
            "OtherPredictionOptions::split x::PredictionOptions::split "
            "PredictionOptions::splits PredictionOptions::split::x");
  EXPECT_EQ(rename_in_message("split: expected an integer", kNames), "split: expected an integer");
  EXPECT_EQ(rename_in_message("", kNames), "");
}

}  // namespace
}  // namespace lpvbox
