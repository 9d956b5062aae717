// All-or-nothing output: every file of a run is first written under a temporary name in the
// output folder, and only when all of them are complete are they renamed into place. If the
// run fails (or the object is destroyed without commit), the temporaries are removed, and so
// is the folder if this object created it - the user never finds a half-written result.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace nlos {

class OutputFolder {
 public:
  // Creates the folder if needed and checks that files can be created in it; throws
  // InputError naming the folder and the reason otherwise.
  explicit OutputFolder(const std::string& dir);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::string& dir() const { return dir_; }
  // A temporary path for `name`; the file becomes `dir/name` on commit().
  std::string stage(const std::string& name);
  // Renames every staged file into place; returns the final paths.
  std::vector<std::string> commit();

 private:
  void discard() noexcept;
  std::string dir_;
  bool created_dir_ = false;
  bool committed_ = false;
  std::string created_top_;  // outermost folder this object created
  std::vector<std::pair<std::string, std::string>> staged_;  // temp, final
};

}  // namespace nlos
