# The software of the C++ rules, for users who run the workflow with --use-conda on
# a machine without Debian's packages. The supported path is Debian 12 with
# tools/setup.sh; this environment is not exercised by CI (no conda channel there).
channels:
  - conda-forge
dependencies:
  - cxx-compiler
  - cmake>=3.22
  - ninja
  - git
  - eigen=3.4
  - cgal-cpp=5.5
  - hdf5=1.10
  - cli11
  - yaml-cpp
  - nlohmann_json
  - spdlog
  - tbb-devel
  - gtest
  - benchmark
