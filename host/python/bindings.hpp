// The parts of the _isohull extension, each adding its functions to the module.
#pragma once

#include <pybind11/pybind11.h>

#include <isohull/extractor.hpp>

namespace isohull::python {

namespace py = pybind11;

void bind_extract(py::module_& m);
void bind_interval(py::module_& m);
void bind_marching_cubes(py::module_& m);
void bind_tables(py::module_& m);
void bind_io(py::module_& m);

// An Extractor for this backend and thread count, from a pool: extractors keep their scratch
// buffers (and Vulkan devices and pipelines) between calls, and each call has one to itself,
// so calls from several Python threads at once are safe. Returned to the pool on destruction.
class PooledExtractor {
public:
    PooledExtractor(Backend backend, int threads);  // with the GIL held
    ~PooledExtractor();                             // with the GIL held
    PooledExtractor(const PooledExtractor&) = delete;
    PooledExtractor& operator=(const PooledExtractor&) = delete;
    Extractor& operator*() { return *extractor_; }
    Extractor* operator->() { return extractor_.get(); }

private:
    Backend backend_;
    int threads_;
    std::unique_ptr<Extractor> extractor_;
};

// "auto", "cpu" or "vulkan"; threads: None for every hardware thread. std::invalid_argument otherwise.
Backend backend_of(const std::string& name);
int threads_of(const std::optional<int>& threads);

}  // namespace isohull::python
