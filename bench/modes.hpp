#pragma once
// The modes of polyshear_bench that live in their own files; argv holds the
// mode's own arguments (after the mode's name).

namespace polyshear::bench {

// polyshear_bench packing FILE.h5 [particles] [settle steps] [timed steps]
int packing_main(int argc, char** argv);

// polyshear_bench replay record|solve ...  (replay_benchmark.cpp)
int replay_main(int argc, char** argv);

}  // namespace polyshear::bench
