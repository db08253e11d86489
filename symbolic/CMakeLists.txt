# costate_symbolic: model file -> GiNaC -> generated C++ (filled in by the generator work)
