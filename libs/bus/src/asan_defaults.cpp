// Linked only into sanitizer builds (see libs/bus/CMakeLists.txt).
extern "C" const char* __asan_default_options();  // NOLINT(bugprone-reserved-identifier)

// Fast DDS 2.9.1 deletes a reader's statistics block with a mismatched size (vendor bug).
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
