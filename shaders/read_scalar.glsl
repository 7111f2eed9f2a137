// The scalar field, bound in its own type: TYPE is 0..7 for u8, i8, u16, i16, u32, i32, f32, f64
// (isohull::ScalarType), one SPIR-V module per type.
#extension GL_EXT_shader_16bit_storage : require
#extension GL_EXT_shader_explicit_arithmetic_types_int8 : require
#extension GL_EXT_shader_explicit_arithmetic_types_int16 : require

#if TYPE == 0
#define SCALAR uint8_t
#elif TYPE == 1
#define SCALAR int8_t
#elif TYPE == 2
#define SCALAR uint16_t
#elif TYPE == 3
#define SCALAR int16_t
#elif TYPE == 4
#define SCALAR uint
#elif TYPE == 5
#define SCALAR int
#elif TYPE == 6
#define SCALAR float
#else
#define SCALAR double
#endif

layout(std430, set = 0, binding = 1) readonly buffer Field { SCALAR field[]; };

// The sign of a value, exactly as the CPU's `double(value) >= isovalue` (the host turns the
// isovalue into a threshold of the field's own type).
uint sign_of(uint v) {
#if TYPE == 6
    const float x = field[v];
    return isnan(x) || isinf(x) ? kMissing : (x >= grid.float_threshold ? kPositive : kNegative);
#elif TYPE == 7
    const double x = field[v];
    return isnan(x) || isinf(x) ? kMissing : (x >= grid.double_iso ? kPositive : kNegative);
#else
    return int64_t(field[v]) >= grid.int_threshold ? kPositive : kNegative;
#endif
}

// The value as a float, as the CPU's static_cast<float>.
float value_as_float(uint v) {
#if TYPE <= 5
    return float(int64_t(field[v]));
#else
    return float(field[v]);
#endif
}
