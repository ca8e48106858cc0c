// dlclose() that keeps the library loaded, LD_PRELOADed into the MPI tests
// of a sanitizer build (tests/CMakeLists.txt). Open MPI 4.1 dlcloses its
// mca_* components at MPI_Finalize, and the memory they never freed is then
// reported by LeakSanitizer with "<unknown module>" frames, which no
// suppression can name; kept loaded, the frames name their library and
// tests/sanitizers/lsan.supp suppresses them by that name. (Open MPI 5 has
// mca_base_component_disable_dlclose for this; 4.1 does not.) Built without
// sanitizers: mpiexec loads it too.
extern "C" int dlclose(void* /*handle*/) { return 0; }
