// A float array held in 8 storage bindings FIRST .. FIRST+7 of `chunk` floats each (the
// host's SplitBuffer; unused bindings repeat the last chunk): arrays larger than one binding
// (maxStorageBufferRange, 128 MiB on lavapipe) stay addressable. Each access picks its chunk
// with a switch, so every binding is accessed statically; no descriptor indexing is needed.
//   CHUNKED_BUFFER(work, 4, writeonly)  declares work0 .. work7 at bindings 4 .. 11
//   CHUNKED_READER(work)                 float work_load(uint i, uint chunk)
//   CHUNKED_WRITER(work)                 void work_store(uint i, uint chunk, float v)
#define CHUNKED_BUFFER(NAME, FIRST, QUALIFIER) \
  layout(std430, binding = FIRST + 0) QUALIFIER buffer NAME##_chunk0 { float NAME##0[]; }; \
  layout(std430, binding = FIRST + 1) QUALIFIER buffer NAME##_chunk1 { float NAME##1[]; }; \
  layout(std430, binding = FIRST + 2) QUALIFIER buffer NAME##_chunk2 { float NAME##2[]; }; \
  layout(std430, binding = FIRST + 3) QUALIFIER buffer NAME##_chunk3 { float NAME##3[]; }; \
  layout(std430, binding = FIRST + 4) QUALIFIER buffer NAME##_chunk4 { float NAME##4[]; }; \
  layout(std430, binding = FIRST + 5) QUALIFIER buffer NAME##_chunk5 { float NAME##5[]; }; \
  layout(std430, binding = FIRST + 6) QUALIFIER buffer NAME##_chunk6 { float NAME##6[]; }; \
  layout(std430, binding = FIRST + 7) QUALIFIER buffer NAME##_chunk7 { float NAME##7[]; };

#define CHUNKED_READER(NAME) \
  float NAME##_load(uint i, uint chunk) { \
    const uint c = i / chunk; \
    const uint k = i - c * chunk; \
    switch (c) { \
      case 0u: return NAME##0[k]; \
      case 1u: return NAME##1[k]; \
      case 2u: return NAME##2[k]; \
      case 3u: return NAME##3[k]; \
      case 4u: return NAME##4[k]; \
      case 5u: return NAME##5[k]; \
      case 6u: return NAME##6[k]; \
      default: return NAME##7[k]; \
    } \
  } \
  vec2 NAME##_load2(uint complex_index, uint chunk) { \
    return vec2(NAME##_load(2u * complex_index, chunk), NAME##_load(2u * complex_index + 1u, chunk)); \
  }

#define CHUNKED_WRITER(NAME) \
  void NAME##_store(uint i, uint chunk, float v) { \
    const uint c = i / chunk; \
    const uint k = i - c * chunk; \
    switch (c) { \
      case 0u: NAME##0[k] = v; break; \
      case 1u: NAME##1[k] = v; break; \
      case 2u: NAME##2[k] = v; break; \
      case 3u: NAME##3[k] = v; break; \
      case 4u: NAME##4[k] = v; break; \
      case 5u: NAME##5[k] = v; break; \
      case 6u: NAME##6[k] = v; break; \
      default: NAME##7[k] = v; break; \
    } \
  } \
  void NAME##_store2(uint complex_index, uint chunk, vec2 v) { \
    NAME##_store(2u * complex_index, chunk, v.x); \
    NAME##_store(2u * complex_index + 1u, chunk, v.y); \
  }
