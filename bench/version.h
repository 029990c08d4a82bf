#pragma once
// The program's version: the commit of the source tree it was built from (cmake/version.cmake),
// with "+changes" when tracked sources differed from it. Each training invocation records it in
// its run folder (invocations.txt), so a run says which program made it.

namespace ocean::bench {

const char* program_version();

}  // namespace ocean::bench
