// Configuration as a plain struct with its defaults written in it, overridable from a JSON file and from
// command-line flags (flags win over the file, the file over the defaults).
//
//   struct ControllerConfig { double rate_hz = 60.0; double rho = 0.2; };
//   ControllerConfig cfg;
//   fg::ConfigBinder bind;
//   bind.add("rate_hz", &cfg.rate_hz, "control rate, Hz");
//   bind.add("rho", &cfg.rho, "modal transition threshold, rad");
//   CLI::App app; bind.add_to_cli(app);       // --rate_hz, --rho, --config FILE
//   app.parse(argc, argv); bind.apply_file(); // loads --config, skipping keys given as flags
//
// An unknown key in a file, or a value of the wrong type, is an error (ConfigError) naming the key.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace fg {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ConfigBinder {
 public:
  void add(const std::string& name, double* value, const std::string& help);
  void add(const std::string& name, int* value, const std::string& help);
  void add(const std::string& name, int64_t* value, const std::string& help);
  void add(const std::string& name, bool* value, const std::string& help);
  void add(const std::string& name, std::string* value, const std::string& help);

  // Adds one --<name> option per field and a --config FILE option.
  void add_to_cli(CLI::App& app);
  // After parsing: loads the --config file if one was given (keys given as flags are kept as flags).
  void apply_file();
  // Loads a JSON object of overrides; throws ConfigError on a missing file, bad JSON, unknown key or type.
  void load_file(const std::string& path);
  void load_json(const nlohmann::json& j, const std::string& origin);
  // The effective configuration, for logs and results.
  nlohmann::json to_json() const;
  const std::string& config_path() const { return config_path_; }

 private:
  struct Field {
    std::string name;
    std::string help;
    std::function<void(const nlohmann::json&)> set;
    std::function<nlohmann::json()> get;
    std::function<CLI::Option*(CLI::App&)> add_option;
    CLI::Option* option = nullptr;
  };
  template <class T>
  void add_field(const std::string& name, T* value, const std::string& help);
  std::vector<Field> fields_;
  std::string config_path_;
};

}  // namespace fg
