// The driver's error messages: a fault in the command line is named and followed by the usage; a
// fault in the scene is named alone, so that its message is the last thing printed. Both exit
// with status 2.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include "io/output_test_support.h"

using Catch::Matchers::Contains;
using Catch::Matchers::EndsWith;

TEST_CASE("dem: a fault in the command line prints the usage, a fault in the scene only its message", "[io][app]") {
  if (std::string(DEM_APP).empty()) return;  // the app is not built
  const std::string app = DEM_APP, mill = DEM_SOURCE_DIR "/examples/stirred_mill.json";
  const dem::test::TempDir dir("driver_errors");
  const std::string never_made = (dir / "out").string();  // by a run that is refused
  struct Case {
    std::string arguments, message;
    bool usage;
  };
  const Case cases[] = {
      {"run " + mill, "dem: error: no output directory given (--out DIR)", true},
      {"check " + mill + " --frobnicate", "dem: error: unknown option '--frobnicate'", true},
      {"check " + mill + " --set", "dem: error: --set needs a value", true},
      {"spin " + mill, "dem: error: unknown command 'spin'", true},
      {"study " + mill + " --out x --dt 1e-6,,2e-6", "dem: error: --dt '1e-6,,2e-6': empty item in the list", true},
      {"check " + mill + " --set generators.0.radius=5.0015",
       "dem: error: generators[0].radius = 5.0015: is more than half the pitch (0.0033 m): each ball would overlap "
       "its lattice neighbours\n",
       false},
      {"check " + mill + " --set stirrer.rpm=fast", "dem: error: stirrer.rpm", false},
      {"run " + mill + " --out " + never_made + " --set time.duration=1e-7",
       "dem: error: time.duration = 1e-07 s: shorter than half a time step (dt = 2e-06 s), so the run would take no "
       "step\n",
       false},
  };
  for (const Case& c : cases) {
    INFO("dem " << c.arguments);
    const auto [printed, status] = dem::test::run_command(app + " " + c.arguments + " 2>&1");
    CHECK(WEXITSTATUS(status) == 2);
    CHECK_THAT(printed, Contains(c.message));
    CHECK((printed.find("usage:\n  dem run SCENE.json") != std::string::npos) == c.usage);
    if (!c.usage && c.message.back() == '\n') CHECK_THAT(printed, EndsWith(c.message));
  }
  CHECK_FALSE(std::filesystem::exists(never_made));
}
