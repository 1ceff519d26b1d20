#pragma once
// LeakSanitizer: SUMO's XML parser (xerces-c, with ICU converters) keeps one-time allocations
// until exit that LSan reports as leaks; they are libsumo's, not the adapter's. Include in one
// source per test executable.

#ifdef __SANITIZE_ADDRESS__
extern "C" __attribute__((used)) const char* __lsan_default_suppressions() {
  return "leak:libxerces-c\nleak:libicuuc\n";
}
#endif
