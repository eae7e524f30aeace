// A shared library that exports code but no gambench manifest.
extern "C" __attribute__((visibility("default"))) int gambench_fixture_answer() { return 42; }
