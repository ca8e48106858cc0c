#include "sim/drivers/plugin_loader.hpp"

#include <dlfcn.h>

#include <stdexcept>

#include "planners/plugin_api.hpp"
#include "sim/io/input_error.hpp"

namespace uavsec {
namespace {

// Owns the dlopen handle; the last planner from it closes it.
struct Library {
  void* handle = nullptr;
  const UavsecPluginV1* entry = nullptr;
  ~Library() {
    if (handle) dlclose(handle);
  }
};

std::shared_ptr<Library> Open(const std::string& path) {
  auto lib = std::make_shared<Library>();
  // RTLD_LOCAL: two plugins may define the same helper symbols.
  lib->handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib->handle) {
    const char* why = dlerror();
    throw InputError("cannot load plugin '" + path + "': " + (why ? why : "unknown error") +
                     (path.find('/') == std::string::npos ? " (give a path, e.g. ./" + path + ")" : ""));
  }
  dlerror();
  void* symbol = dlsym(lib->handle, UAVSEC_PLUGIN_ENTRY_SYMBOL);
  if (!symbol) {
    throw InputError("'" + path + "' is not a uavsec planner plugin: it does not export " UAVSEC_PLUGIN_ENTRY_SYMBOL
                     " (see docs/planners.md)");
  }
  const UavsecPluginV1* entry = reinterpret_cast<UavsecPluginEntry>(symbol)();
  if (!entry) throw InputError("plugin '" + path + "': " UAVSEC_PLUGIN_ENTRY_SYMBOL "() returned null");
  if (entry->abi_version != UAVSEC_PLUGIN_ABI_VERSION) {
    throw InputError("plugin '" + path + "' was built for plugin ABI " + std::to_string(entry->abi_version) +
                     ", this uavsec has " + std::to_string(UAVSEC_PLUGIN_ABI_VERSION) + "; rebuild it");
  }
  if (!entry->name || !entry->create || !entry->destroy) {
    throw InputError("plugin '" + path + "': its description lacks a name, create or destroy");
  }
  lib->entry = entry;
  return lib;
}

// Forwards to the plugin's planner, keeping its library loaded.
class PluginPlanner final : public Planner {
 public:
  PluginPlanner(std::shared_ptr<Library> lib, Planner* inner)
      : Planner(inner->name()), lib_(std::move(lib)), inner_(inner) {}
  ~PluginPlanner() override { lib_->entry->destroy(inner_); }

  // What built-in planners get, plugins get: the seed, a start plan, and
  // their iteration history in compare.
  const std::vector<PlannerIteration>& iterations() const override { return inner_->iterations(); }
  void SetSeed(std::uint64_t seed) override { inner_->SetSeed(seed); }
  bool TakesInitialPlan() const override { return inner_->TakesInitialPlan(); }
  void SetInitialPlan(Plan plan) override { inner_->SetInitialPlan(std::move(plan)); }

 private:
  void DoStart(const World& world) override { inner_->Start(world); }
  SlotCommand DoCommand(const Observation& observation) override { return inner_->Command(observation); }

  std::shared_ptr<Library> lib_;
  Planner* inner_;
};

}  // namespace

PluginInfo InspectPlugin(const std::string& path) {
  const auto lib = Open(path);
  return {lib->entry->name, lib->entry->description ? lib->entry->description : ""};
}

std::unique_ptr<Planner> LoadPluginPlanner(const std::string& path, const std::string& name,
                                           const PlannerOptions& options) {
  auto lib = Open(path);
  if (name != lib->entry->name) {
    throw InputError("plugin '" + path + "' provides planner '" + lib->entry->name + "', not '" + name + "'");
  }
  Planner* inner = nullptr;
  try {
    inner = lib->entry->create(&options);
  } catch (const std::invalid_argument& e) {  // a bad --option: bad input, exit 2
    throw InputError("planner '" + name + "' (plugin '" + path + "'): " + e.what());
  } catch (const std::exception& e) {
    throw PlannerError("planner '" + name + "' (plugin '" + path + "'): " + e.what());
  } catch (...) {
    throw PlannerError("planner '" + name + "' (plugin '" + path + "'): create() threw an unknown exception");
  }
  if (!inner) throw PlannerError("planner '" + name + "' (plugin '" + path + "'): create() returned null");
  return std::make_unique<PluginPlanner>(std::move(lib), inner);
}

}  // namespace uavsec
