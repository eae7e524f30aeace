// One way for a test to check an error's text, in the spirit of Drake's
// DRAKE_EXPECT_THROWS_MESSAGE: `statement` must throw `exception` (or a type derived
// from it) whose what() matches the gmock `matcher`, e.g.
//   GAMBENCH_EXPECT_THROWS_MESSAGE(load(file), ConfigErrors, HasSubstr("file.toml:3:9"));
// A missing or different exception fails with what was thrown instead.
// GAMBENCH_EXPECT_CONFIG_ERROR also checks the ConfigError's key.
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include <gambench/config.hpp>

#define GAMBENCH_EXPECT_THROWS_MESSAGE(statement, exception, matcher) \
  EXPECT_THAT([&] { static_cast<void>(statement); }, ::testing::ThrowsMessage<exception>(matcher))

#define GAMBENCH_EXPECT_CONFIG_ERROR(statement, config_key, matcher)                                       \
  EXPECT_THAT([&] { static_cast<void>(statement); },                                                        \
              ::testing::Throws<::gambench::ConfigError>(::testing::AllOf(                                  \
                  ::testing::ResultOf([](const ::gambench::ConfigError& e) { return e.key(); }, config_key), \
                  ::testing::ResultOf([](const ::gambench::ConfigError& e) { return std::string(e.what()); }, matcher))))
