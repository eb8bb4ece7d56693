#include "fg/common/config.hpp"

#include <fstream>

namespace fg {

template <class T>
void ConfigBinder::add_field(const std::string& name, T* value, const std::string& help) {
  for (const auto& f : fields_) {
    if (f.name == name) throw ConfigError("config key '" + name + "' bound twice");
  }
  Field f;
  f.name = name;
  f.help = help;
  f.set = [value, name](const nlohmann::json& j) {
    try {
      if constexpr (std::is_same_v<T, bool>) {
        if (!j.is_boolean()) throw ConfigError("expected true/false");
      } else if constexpr (std::is_same_v<T, std::string>) {
        if (!j.is_string()) throw ConfigError("expected a string");
      } else if constexpr (std::is_integral_v<T>) {
        if (!j.is_number_integer()) throw ConfigError("expected an integer");
      } else {
        if (!j.is_number()) throw ConfigError("expected a number");
      }
      *value = j.get<T>();
    } catch (const std::exception& e) {
      throw ConfigError("config key '" + name + "': " + e.what());
    }
  };
  f.get = [value]() { return nlohmann::json(*value); };
  f.add_option = [value, name, help](CLI::App& app) {
    return app.add_option("--" + name, *value, help)->capture_default_str();
  };
  fields_.push_back(std::move(f));
}

void ConfigBinder::add(const std::string& name, double* value, const std::string& help) { add_field(name, value, help); }
void ConfigBinder::add(const std::string& name, int* value, const std::string& help) { add_field(name, value, help); }
void ConfigBinder::add(const std::string& name, int64_t* value, const std::string& help) { add_field(name, value, help); }
void ConfigBinder::add(const std::string& name, bool* value, const std::string& help) { add_field(name, value, help); }
void ConfigBinder::add(const std::string& name, std::string* value, const std::string& help) {
  add_field(name, value, help);
}

void ConfigBinder::add_to_cli(CLI::App& app) {
  for (auto& f : fields_) f.option = f.add_option(app);
  app.add_option("--config", config_path_, "JSON file of configuration overrides (flags win over it)");
}

void ConfigBinder::apply_file() {
  if (config_path_.empty()) return;
  load_file(config_path_);
}

void ConfigBinder::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot open config file '" + path + "'");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw ConfigError("config file '" + path + "' is not valid JSON: " + e.what());
  }
  load_json(j, path);
}

void ConfigBinder::load_json(const nlohmann::json& j, const std::string& origin) {
  if (!j.is_object()) throw ConfigError(origin + ": expected a JSON object of key: value");
  for (auto it = j.begin(); it != j.end(); ++it) {
    Field* field = nullptr;
    for (auto& f : fields_) {
      if (f.name == it.key()) field = &f;
    }
    if (field == nullptr) throw ConfigError(origin + ": unknown config key '" + it.key() + "'");
    if (field->option != nullptr && field->option->count() > 0) continue;  // the flag wins
    field->set(it.value());
  }
}

nlohmann::json ConfigBinder::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : fields_) j[f.name] = f.get();
  return j;
}

}  // namespace fg
