#include <regionmill/io/loaded_model.h>

#include <utility>

#include <regionmill/kernel/error.h>

namespace regionmill {

LoadedModel take_all_surfaces(CadModel file) {
  LoadedModel out;
  out.file_count = file.model.surfaces.size();
  out.index.resize(out.file_count);
  for (std::size_t k = 0; k < out.file_count; ++k) out.index[k] = k;
  out.model = std::move(file.model);
  out.cad = std::move(file.faces);
  return out;
}

LoadedModel select_surfaces(CadModel file, const std::vector<std::size_t>& index,
                            std::string selection) {
  const std::size_t count = file.model.surfaces.size();
  if (index.empty()) throw ArgumentError("select_surfaces: no face selected");
  for (std::size_t k = 0; k < index.size(); ++k) {
    if (index[k] >= count)
      throw ArgumentError("select_surfaces: face " + std::to_string(index[k]) +
                          " is not in the file (it has " + std::to_string(count) + ")");
    if (k > 0 && !(index[k - 1] < index[k]))
      throw ArgumentError("select_surfaces: face indices must be strictly ascending");
  }
  LoadedModel out;
  out.file_count = count;
  out.index = index;
  out.selection = std::move(selection);
  out.model.units = file.model.units;
  out.model.oriented = file.model.oriented;
  for (std::size_t k : index) {
    out.model.surfaces.push_back(file.model.surfaces[k]);
    if (!file.faces.empty()) out.cad.push_back(std::move(file.faces[k]));
  }
  out.whole = std::move(file.model);
  return out;
}

}  // namespace regionmill
