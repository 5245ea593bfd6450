#include "maglev/runtime/output_writers.hpp"

#include <stdexcept>

#include "maglev/runtime/dds_context.hpp"

namespace maglev::runtime {

NamedWriter create_output_writer(DdsContext& dds, const OutputPublisher& outputs,
                                 std::size_t output) {
  const std::string& topic = outputs.topic(output);
  return {topic, dds.create_writer(dds.topic(topic, outputs.codec(output).make_type_support()),
                                   kDataWriterProfile)};
}

std::vector<NamedWriter> create_output_writers(DdsContext& dds, const OutputPublisher& outputs) {
  std::vector<NamedWriter> writers;
  for (std::size_t i = 0; i < outputs.size(); ++i)
    writers.push_back(create_output_writer(dds, outputs, i));
  return writers;
}

void write_output(const NamedWriter& writer, void* sample, std::int64_t step) {
  if (!writer.second->write(sample))
    throw std::runtime_error("DDS write failed on topic " + writer.first + " at step " +
                             std::to_string(step));
}

}  // namespace maglev::runtime
