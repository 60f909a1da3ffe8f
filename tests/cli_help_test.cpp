// End to end: every subcommand's --help lists its options with their defaults, and a missing
// or unknown subcommand fails (tests/support/cli.hpp spawns the built snakesim).
#include "tests/support/cli.hpp"

namespace {

using namespace snake::test::cli;
namespace fs = std::filesystem;
using nlohmann::json;

// ---- help -----------------------------------------------------------------------------------

// The help line of `opt` reads "  --opt TYPE=DEFAULT ...", TYPE in capitals (CLI11's format).
bool shows_default(const std::string& help, const std::string& opt) {
  const size_t at = help.find("  " + opt + " ");
  if (at == std::string::npos) return false;
  const size_t b = at + opt.size() + 3;
  const size_t e = help.find_first_of(" \n", b);
  const std::string type = help.substr(b, e == std::string::npos ? std::string::npos : e - b);
  const size_t eq = type.find('=');
  return !type.empty() && std::isupper(static_cast<unsigned char>(type[0])) &&
         eq != std::string::npos && eq + 1 < type.size();
}

TEST(CliHelp, EachSubcommandListsItsOptionsWithDefaults) {
  struct Want {
    const char* command;
    std::vector<const char*> texts;
    std::vector<const char*> with_default;
  };
  const std::vector<Want> wants = {
      {"run",
       {"--out", "--duration", "--dt", "--sample-rate", "--frames", "--fps", "--width", "--height",
        "--video", "--quiet", "--camera", "--detector", "=30", "=1280", "=720", "=follow", "=auto",
        "default: the scene's"},
       {"--fps", "--width", "--height", "--camera", "--detector"}},
      {"validate", {"scene", "Scene file (JSON)"}, {}},
      {"figures",
       {"--out", "--scene", "--open-scene", "--duration", "--width", "--height", "paper.json",
        "open_ground.json", "default: the scenes'"},
       {"--scene", "--open-scene", "--width", "--height"}},
      {"plot", {"--out", "--scene", "default: DIR/plots"}, {}},
  };
  for (const Want& w : wants) {
    SCOPED_TRACE(w.command);
    const Proc p = run({w.command, "--help"});
    EXPECT_EQ(p.code, 0) << describe(p);
    for (const char* t : w.texts) EXPECT_NE(p.out.find(t), std::string::npos) << t << "\n" << p.out;
    // Every option with a built-in default shows it ("--fps INT:POSITIVE=30").
    for (const char* opt : w.with_default) {
      EXPECT_TRUE(shows_default(p.out, opt)) << opt << " has no default\n" << p.out;
    }
  }
  const Proc top = run({"--help"});
  EXPECT_EQ(top.code, 0) << describe(top);
  for (const char* c : {"run", "validate", "figures", "plot"})
    EXPECT_NE(top.out.find(c), std::string::npos) << c << "\n" << top.out;
}

TEST(CliHelp, NoSubcommandOrUnknownSubcommandFails) {
  const Proc none = run({});
  EXPECT_NE(none.code, 0) << describe(none);
  EXPECT_FALSE(none.err.empty());
  const Proc unknown = run({"simulate", "x.json"});
  EXPECT_NE(unknown.code, 0) << describe(unknown);
  EXPECT_FALSE(unknown.err.empty()) << describe(unknown);
}

}  // namespace
