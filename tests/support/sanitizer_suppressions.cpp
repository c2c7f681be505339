// Leaks that are not ours, for LeakSanitizer builds (-DLIGHTPLAN_SANITIZE=ON); harmless otherwise.
//
// OpenImageIO 2.4's PNG reader passes a temporary std::string from geterror() to png_error(),
// which longjmps past its destructor, so every truncated PNG leaks ~30 bytes. Fixed upstream in
// AcademySoftwareFoundation/OpenImageIO#5289; Debian 12's 2.4.7 still has it. LSan's default fast
// unwinder stops at geterror() inside the library, so the caller cannot be named here.
extern "C" __attribute__((visibility("default"), used)) const char* __lsan_default_suppressions() {
  return "leak:OpenImageIO_v2_4::ImageInput::geterror\n";
}
