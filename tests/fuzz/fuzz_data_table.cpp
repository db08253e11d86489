// A data table (plugin/data_table): the CSV of a data function, with linear and spline interpolation.
#include "costate/data_table.hpp"
#include "costate/errors.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = costate_fuzz::WriteInput(data, size, ".csv");
  for (const auto interpolation : {costate::Interpolation::kLinear, costate::Interpolation::kSpline}) {
    try {
      costate::DataTableOptions options;
      options.interpolation = interpolation;
      const costate::DataTable table = costate::DataTable::FromCsv(path, options);
      double value = 0.0, slope = 0.0;
      table.Evaluate(0.5 * (table.Begin() + table.End()), &value, &slope);
    } catch (const costate::InputError& e) {
      costate_fuzz::RequireNamesFile(e, path);
    }
  }
  return 0;
}
