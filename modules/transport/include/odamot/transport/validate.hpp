#pragma once

// Content checks per message type, run by the node base on every message it
// receives and publishes. Each throws MessageError naming the field and what
// was expected: non-finite values (NaN, inf), array sizes that differ from
// their count fields (LCM would read past the vector when encoding), sizes
// that contradict the geometry, out-of-range enums.

namespace odamot {
class header_t;
class image_t;
class features_t;
class flow_t;
class track_list_t;
class sample_set_t;
class model_set_t;
class module_status_t;
class control_t;
}  // namespace odamot

namespace odamot::transport {

void validate(const header_t& header);
void validate(const image_t& msg);
void validate(const features_t& msg);
void validate(const flow_t& msg);
void validate(const track_list_t& msg);
void validate(const sample_set_t& msg);
void validate(const model_set_t& msg);
void validate(const module_status_t& msg);
void validate(const control_t& msg);

}  // namespace odamot::transport
