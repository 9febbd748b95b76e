// Which build wrote an output: outputs record it next to the version, so a result (or a
// history replayed across builds) can be traced to its source revision.
#pragma once

namespace tstune {

// The source's git revision at build time ("git describe --always"), with "-dirty" when
// CMakeLists.txt, src or include differ from it; refreshed at every build; "unknown" when
// the source is not a git checkout.
const char* BuildRevision();

}  // namespace tstune
