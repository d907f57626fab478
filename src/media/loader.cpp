// Finds and loads the media plugin (include/eyecontact/media/media.hpp).
#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <system_error>

#include <fmt/format.h>

#include "eyecontact/core/logging.hpp"
#include "eyecontact/media/media.hpp"

namespace eyecontact::media {

namespace {

struct Loaded {
  const Plugin* plugin = nullptr;
  std::string why;
  std::string path;
};

std::once_flag g_once;
Loaded g_loaded;
std::atomic<bool> g_loaded_ok{false};

Loaded load_first() {
  Loaded out;
  for (const std::string& path : search_path()) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      out.why += fmt::format("{}{}: no such file", out.why.empty() ? "" : "; ", path);
      continue;
    }
    std::string why;
    if (const Plugin* p = load_from(path, &why)) {
      out.plugin = p;
      out.why.clear();
      out.path = path;
      logging::get("core")->debug("media: plugin {}", path);
      return out;
    }
    out.why += fmt::format("{}{}", out.why.empty() ? "" : "; ", why);
  }
  logging::get("core")->warn("media: no plugin, so no camera, eye window, video or images: {}",
                              out.why);
  return out;
}

}  // namespace

std::vector<std::string> search_path() {
  std::vector<std::string> places;
  if (const char* env = std::getenv("EYECONTACT_MEDIA_PLUGIN"); env != nullptr && *env != '\0') {
    places.emplace_back(env);
    return places;  // an explicit choice is the only one
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec)
    places.push_back((exe.parent_path() / EYECONTACT_MEDIA_FROM_BINDIR / "eyecontact-media.so")
                         .lexically_normal()
                         .string());
  places.emplace_back(EYECONTACT_MEDIA_BUILD_PATH);
  places.emplace_back(EYECONTACT_MEDIA_INSTALL_PATH);
  return places;
}

const Plugin* load_from(const std::string& path, std::string* why) {
  // RTLD_LOCAL: the plugin's OpenCV modules (and theirs) stay out of the global symbol scope.
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* e = ::dlerror();
    if (why) *why = fmt::format("{}: {}", path, e ? e : "cannot be loaded");
    return nullptr;
  }
  using Entry = const Plugin* (*)();
  void* sym = ::dlsym(handle, kEntryPoint);
  if (sym == nullptr) {
    if (why) *why = fmt::format("{}: no entry point {}", path, kEntryPoint);
    ::dlclose(handle);
    return nullptr;
  }
  Entry entry;
  static_assert(sizeof entry == sizeof sym);
  std::memcpy(&entry, &sym, sizeof entry);  // POSIX: a data pointer that is a function's address
  const Plugin* p = entry();
  if (p == nullptr || p->abi != kAbi) {
    if (why)
      *why = fmt::format("{}: plugin ABI {} (this program's: {})", path, p ? p->abi : -1, kAbi);
    ::dlclose(handle);
    return nullptr;
  }
  return p;  // never unloaded: its objects may outlive any caller
}

const Plugin* plugin(std::string* why) {
  std::call_once(g_once, [] {
    g_loaded = load_first();
    g_loaded_ok.store(g_loaded.plugin != nullptr, std::memory_order_release);
  });
  if (why) *why = g_loaded.why;
  return g_loaded.plugin;
}

bool loaded() { return g_loaded_ok.load(std::memory_order_acquire); }

std::string loaded_path() { return loaded() ? g_loaded.path : std::string(); }

}  // namespace eyecontact::media
