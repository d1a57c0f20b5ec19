/* Golden vectors of Neural Semiconductor CNU3232S, written by anticipator. Each array is its CSV
   table row-major (columns as in the CSV header). Do not edit: regenerate. */
#ifndef ANTICIPATOR_VECTORS_H
#define ANTICIPATOR_VECTORS_H
#include <stdint.h>

/* The modes and constants no table holds (also in manifest.json, config.chip). */
#define MODE_OVERFLOW_SATURATE 0
#define MODE_OVERFLOW_WRAP 1
/* overflow: Saturate (digital.overflow: an accumulator add that leaves ACCUMULATOR_BITS saturates or keeps the low bits) */
#define MODE_OVERFLOW MODE_OVERFLOW_SATURATE
#define MODE_ROUNDING_TRUNCATE 0
#define MODE_ROUNDING_ROUND_HALF_UP 1
#define MODE_ROUNDING_ROUND_HALF_EVEN 2
/* rounding: RoundHalfUp (digital.rounding of the accumulator's shift down to the table index) */
#define MODE_ROUNDING MODE_ROUNDING_ROUND_HALF_UP
#define MODE_ACCUMULATION_BIT_SERIAL 0
#define MODE_ACCUMULATION_WORD_PARALLEL 1
/* accumulation: BitSerial (digital.timing.accumulation: changes cycles.csv only) */
#define MODE_ACCUMULATION MODE_ACCUMULATION_BIT_SERIAL
/* width of an input word, two's complement bits */
#define INPUT_BITS 8
/* width of a weight, two's complement bits */
#define WEIGHT_BITS 8
/* width of the bias register, two's complement bits */
#define BIAS_BITS 24
/* width of a node's accumulator, two's complement bits */
#define ACCUMULATOR_BITS 24
/* width of the table index (signed), two's complement bits */
#define ACTIVATION_INDEX_BITS 8
/* width of a table entry, a node's output word, two's complement bits */
#define ACTIVATION_OUTPUT_BITS 8
/* log2 of the span: the table covers pre-activations in +-2^ACTIVATION_SPAN_LOG2 */
#define ACTIVATION_SPAN_LOG2 3
/* 1: weights past their word were clipped (and counted); 0: refused */
#define SATURATE_WEIGHTS 1

/* formats: layer, inputs, nodes, input_frac, weight_frac, index_shift, worst_case_bits, units, chains, longest_chain, layer_cycles, bus_cycles */
#define FORMATS_ROWS 3
#define FORMATS_COLS 12
static const int32_t formats[36] = {
    1, 3, 2, 7, 6, 9, 16, 1, 1, 1, 256, 27,
    2, 2, 2, 7, 7, 10, 16, 1, 1, 1, 256, 18,
    3, 2, 1, 7, 6, 9, 15, 1, 1, 1, 256, 18,
};

/* weights_l1: node, input, weight */
#define WEIGHTS_L1_ROWS 6
#define WEIGHTS_L1_COLS 3
static const int16_t weights_l1[18] = {
    0, 0, 32,
    0, 1, -19,
    0, 2, 43,
    1, 0, 49,
    1, 1, -16,
    1, 2, 72,
};

/* biases_l1: node, bias */
#define BIASES_L1_ROWS 2
#define BIASES_L1_COLS 2
static const int32_t biases_l1[4] = {
    0, -3298,
    1, -11113,
};

/* weights_l2: node, input, weight */
#define WEIGHTS_L2_ROWS 4
#define WEIGHTS_L2_COLS 3
static const int16_t weights_l2[12] = {
    0, 0, 32,
    0, 1, -73,
    1, 0, 70,
    1, 1, 12,
};

/* biases_l2: node, bias */
#define BIASES_L2_ROWS 2
#define BIASES_L2_COLS 2
static const int32_t biases_l2[4] = {
    0, -778,
    1, -11372,
};

/* weights_l3: node, input, weight */
#define WEIGHTS_L3_ROWS 2
#define WEIGHTS_L3_COLS 3
static const int16_t weights_l3[6] = {
    0, 0, 0,
    0, 1, -83,
};

/* biases_l3: node, bias */
#define BIASES_L3_ROWS 1
#define BIASES_L3_COLS 2
static const int32_t biases_l3[2] = {
    0, 2105,
};

/* activation_table: index, value */
#define ACTIVATION_TABLE_ROWS 256
#define ACTIVATION_TABLE_COLS 2
static const int16_t activation_table[512] = {
    -128, -127,
    -127, -127,
    -126, -127,
    -125, -127,
    -124, -127,
    -123, -127,
    -122, -127,
    -121, -127,
    -120, -127,
    -119, -127,
    -118, -127,
    -117, -127,
    -116, -127,
    -115, -127,
    -114, -127,
    -113, -127,
    -112, -127,
    -111, -127,
    -110, -127,
    -109, -127,
    -108, -127,
    -107, -127,
    -106, -127,
    -105, -127,
    -104, -127,
    -103, -127,
    -102, -127,
    -101, -127,
    -100, -127,
    -99, -127,
    -98, -127,
    -97, -127,
    -96, -127,
    -95, -127,
    -94, -127,
    -93, -127,
    -92, -127,
    -91, -127,
    -90, -127,
    -89, -127,
    -88, -127,
    -87, -127,
    -86, -127,
    -85, -127,
    -84, -127,
    -83, -127,
    -82, -126,
    -81, -126,
    -80, -126,
    -79, -126,
    -78, -126,
    -77, -126,
    -76, -126,
    -75, -126,
    -74, -126,
    -73, -125,
    -72, -125,
    -71, -125,
    -70, -125,
    -69, -125,
    -68, -124,
    -67, -124,
    -66, -124,
    -65, -124,
    -64, -123,
    -63, -123,
    -62, -123,
    -61, -122,
    -60, -122,
    -59, -122,
    -58, -121,
    -57, -121,
    -56, -120,
    -55, -120,
    -54, -120,
    -53, -119,
    -52, -118,
    -51, -118,
    -50, -117,
    -49, -117,
    -48, -116,
    -47, -115,
    -46, -114,
    -45, -113,
    -44, -113,
    -43, -112,
    -42, -111,
    -41, -110,
    -40, -109,
    -39, -107,
    -38, -106,
    -37, -105,
    -36, -104,
    -35, -102,
    -34, -101,
    -33, -99,
    -32, -97,
    -31, -96,
    -30, -94,
    -29, -92,
    -28, -90,
    -27, -88,
    -26, -86,
    -25, -84,
    -24, -81,
    -23, -79,
    -22, -76,
    -21, -74,
    -20, -71,
    -19, -68,
    -18, -65,
    -17, -62,
    -16, -59,
    -15, -56,
    -14, -53,
    -13, -49,
    -12, -46,
    -11, -42,
    -10, -39,
    -9, -35,
    -8, -31,
    -7, -28,
    -6, -24,
    -5, -20,
    -4, -16,
    -3, -12,
    -2, -8,
    -1, -4,
    0, 0,
    1, 4,
    2, 8,
    3, 12,
    4, 16,
    5, 20,
    6, 24,
    7, 28,
    8, 31,
    9, 35,
    10, 39,
    11, 42,
    12, 46,
    13, 49,
    14, 53,
    15, 56,
    16, 59,
    17, 62,
    18, 65,
    19, 68,
    20, 71,
    21, 74,
    22, 76,
    23, 79,
    24, 81,
    25, 84,
    26, 86,
    27, 88,
    28, 90,
    29, 92,
    30, 94,
    31, 96,
    32, 97,
    33, 99,
    34, 101,
    35, 102,
    36, 104,
    37, 105,
    38, 106,
    39, 107,
    40, 109,
    41, 110,
    42, 111,
    43, 112,
    44, 113,
    45, 113,
    46, 114,
    47, 115,
    48, 116,
    49, 117,
    50, 117,
    51, 118,
    52, 118,
    53, 119,
    54, 120,
    55, 120,
    56, 120,
    57, 121,
    58, 121,
    59, 122,
    60, 122,
    61, 122,
    62, 123,
    63, 123,
    64, 123,
    65, 124,
    66, 124,
    67, 124,
    68, 124,
    69, 125,
    70, 125,
    71, 125,
    72, 125,
    73, 125,
    74, 126,
    75, 126,
    76, 126,
    77, 126,
    78, 126,
    79, 126,
    80, 126,
    81, 126,
    82, 126,
    83, 127,
    84, 127,
    85, 127,
    86, 127,
    87, 127,
    88, 127,
    89, 127,
    90, 127,
    91, 127,
    92, 127,
    93, 127,
    94, 127,
    95, 127,
    96, 127,
    97, 127,
    98, 127,
    99, 127,
    100, 127,
    101, 127,
    102, 127,
    103, 127,
    104, 127,
    105, 127,
    106, 127,
    107, 127,
    108, 127,
    109, 127,
    110, 127,
    111, 127,
    112, 127,
    113, 127,
    114, 127,
    115, 127,
    116, 127,
    117, 127,
    118, 127,
    119, 127,
    120, 127,
    121, 127,
    122, 127,
    123, 127,
    124, 127,
    125, 127,
    126, 127,
    127, 127,
};

/* unit_slots: unit, layer, chain, position, slot, module, input */
#define UNIT_SLOTS_ROWS 63
#define UNIT_SLOTS_COLS 7
static const int32_t unit_slots[441] = {
    0, 1, 0, 0, 0, 0, 0,
    0, 1, 0, 0, 1, 0, 1,
    0, 1, 0, 0, 2, 0, 2,
    0, 1, 0, 0, 3, 1, 0,
    0, 1, 0, 0, 4, 1, 1,
    0, 1, 0, 0, 5, 1, 2,
    0, 1, 0, 0, 6, 2, 0,
    0, 1, 0, 0, 7, 2, 1,
    0, 1, 0, 0, 8, 2, 2,
    0, 1, 0, 0, 9, 3, 0,
    0, 1, 0, 0, 10, 3, 1,
    0, 1, 0, 0, 11, 3, 2,
    0, 1, 0, 0, 12, 4, 0,
    0, 1, 0, 0, 13, 4, 1,
    0, 1, 0, 0, 14, 4, 2,
    0, 1, 0, 0, 15, 5, 0,
    0, 1, 0, 0, 16, 5, 1,
    0, 1, 0, 0, 17, 5, 2,
    0, 1, 0, 0, 18, 6, 0,
    0, 1, 0, 0, 19, 6, 1,
    0, 1, 0, 0, 20, 6, 2,
    0, 1, 0, 0, 21, 7, 0,
    0, 1, 0, 0, 22, 7, 1,
    0, 1, 0, 0, 23, 7, 2,
    0, 1, 0, 0, 24, 8, 0,
    0, 1, 0, 0, 25, 8, 1,
    0, 1, 0, 0, 26, 8, 2,
    1, 2, 0, 0, 0, 0, 0,
    1, 2, 0, 0, 1, 0, 1,
    1, 2, 0, 0, 2, 1, 0,
    1, 2, 0, 0, 3, 1, 1,
    1, 2, 0, 0, 4, 2, 0,
    1, 2, 0, 0, 5, 2, 1,
    1, 2, 0, 0, 6, 3, 0,
    1, 2, 0, 0, 7, 3, 1,
    1, 2, 0, 0, 8, 4, 0,
    1, 2, 0, 0, 9, 4, 1,
    1, 2, 0, 0, 10, 5, 0,
    1, 2, 0, 0, 11, 5, 1,
    1, 2, 0, 0, 12, 6, 0,
    1, 2, 0, 0, 13, 6, 1,
    1, 2, 0, 0, 14, 7, 0,
    1, 2, 0, 0, 15, 7, 1,
    1, 2, 0, 0, 16, 8, 0,
    1, 2, 0, 0, 17, 8, 1,
    2, 3, 0, 0, 0, 0, 0,
    2, 3, 0, 0, 1, 0, 1,
    2, 3, 0, 0, 2, 1, 0,
    2, 3, 0, 0, 3, 1, 1,
    2, 3, 0, 0, 4, 2, 0,
    2, 3, 0, 0, 5, 2, 1,
    2, 3, 0, 0, 6, 3, 0,
    2, 3, 0, 0, 7, 3, 1,
    2, 3, 0, 0, 8, 4, 0,
    2, 3, 0, 0, 9, 4, 1,
    2, 3, 0, 0, 10, 5, 0,
    2, 3, 0, 0, 11, 5, 1,
    2, 3, 0, 0, 12, 6, 0,
    2, 3, 0, 0, 13, 6, 1,
    2, 3, 0, 0, 14, 7, 0,
    2, 3, 0, 0, 15, 7, 1,
    2, 3, 0, 0, 16, 8, 0,
    2, 3, 0, 0, 17, 8, 1,
};

/* unit_nodes: layer, chain, node_slot, module, node */
#define UNIT_NODES_ROWS 45
#define UNIT_NODES_COLS 5
static const int32_t unit_nodes[225] = {
    1, 0, 0, 0, 0,
    1, 0, 1, 0, 1,
    1, 0, 2, 1, 0,
    1, 0, 3, 1, 1,
    1, 0, 4, 2, 0,
    1, 0, 5, 2, 1,
    1, 0, 6, 3, 0,
    1, 0, 7, 3, 1,
    1, 0, 8, 4, 0,
    1, 0, 9, 4, 1,
    1, 0, 10, 5, 0,
    1, 0, 11, 5, 1,
    1, 0, 12, 6, 0,
    1, 0, 13, 6, 1,
    1, 0, 14, 7, 0,
    1, 0, 15, 7, 1,
    1, 0, 16, 8, 0,
    1, 0, 17, 8, 1,
    2, 0, 0, 0, 0,
    2, 0, 1, 0, 1,
    2, 0, 2, 1, 0,
    2, 0, 3, 1, 1,
    2, 0, 4, 2, 0,
    2, 0, 5, 2, 1,
    2, 0, 6, 3, 0,
    2, 0, 7, 3, 1,
    2, 0, 8, 4, 0,
    2, 0, 9, 4, 1,
    2, 0, 10, 5, 0,
    2, 0, 11, 5, 1,
    2, 0, 12, 6, 0,
    2, 0, 13, 6, 1,
    2, 0, 14, 7, 0,
    2, 0, 15, 7, 1,
    2, 0, 16, 8, 0,
    2, 0, 17, 8, 1,
    3, 0, 0, 0, 0,
    3, 0, 1, 1, 0,
    3, 0, 2, 2, 0,
    3, 0, 3, 3, 0,
    3, 0, 4, 4, 0,
    3, 0, 5, 5, 0,
    3, 0, 6, 6, 0,
    3, 0, 7, 7, 0,
    3, 0, 8, 8, 0,
};

/* unit_weights: unit, node_slot, slot, weight */
#define UNIT_WEIGHTS_ROWS 108
#define UNIT_WEIGHTS_COLS 4
static const int16_t unit_weights[432] = {
    0, 0, 0, 32,
    0, 1, 0, 49,
    0, 0, 1, -19,
    0, 1, 1, -16,
    0, 0, 2, 43,
    0, 1, 2, 72,
    0, 2, 3, 32,
    0, 3, 3, 49,
    0, 2, 4, -19,
    0, 3, 4, -16,
    0, 2, 5, 43,
    0, 3, 5, 72,
    0, 4, 6, 32,
    0, 5, 6, 49,
    0, 4, 7, -19,
    0, 5, 7, -16,
    0, 4, 8, 43,
    0, 5, 8, 72,
    0, 6, 9, 32,
    0, 7, 9, 49,
    0, 6, 10, -19,
    0, 7, 10, -16,
    0, 6, 11, 43,
    0, 7, 11, 72,
    0, 8, 12, 32,
    0, 9, 12, 49,
    0, 8, 13, -19,
    0, 9, 13, -16,
    0, 8, 14, 43,
    0, 9, 14, 72,
    0, 10, 15, 32,
    0, 11, 15, 49,
    0, 10, 16, -19,
    0, 11, 16, -16,
    0, 10, 17, 43,
    0, 11, 17, 72,
    0, 12, 18, 32,
    0, 13, 18, 49,
    0, 12, 19, -19,
    0, 13, 19, -16,
    0, 12, 20, 43,
    0, 13, 20, 72,
    0, 14, 21, 32,
    0, 15, 21, 49,
    0, 14, 22, -19,
    0, 15, 22, -16,
    0, 14, 23, 43,
    0, 15, 23, 72,
    0, 16, 24, 32,
    0, 17, 24, 49,
    0, 16, 25, -19,
    0, 17, 25, -16,
    0, 16, 26, 43,
    0, 17, 26, 72,
    1, 0, 0, 32,
    1, 1, 0, 70,
    1, 0, 1, -73,
    1, 1, 1, 12,
    1, 2, 2, 32,
    1, 3, 2, 70,
    1, 2, 3, -73,
    1, 3, 3, 12,
    1, 4, 4, 32,
    1, 5, 4, 70,
    1, 4, 5, -73,
    1, 5, 5, 12,
    1, 6, 6, 32,
    1, 7, 6, 70,
    1, 6, 7, -73,
    1, 7, 7, 12,
    1, 8, 8, 32,
    1, 9, 8, 70,
    1, 8, 9, -73,
    1, 9, 9, 12,
    1, 10, 10, 32,
    1, 11, 10, 70,
    1, 10, 11, -73,
    1, 11, 11, 12,
    1, 12, 12, 32,
    1, 13, 12, 70,
    1, 12, 13, -73,
    1, 13, 13, 12,
    1, 14, 14, 32,
    1, 15, 14, 70,
    1, 14, 15, -73,
    1, 15, 15, 12,
    1, 16, 16, 32,
    1, 17, 16, 70,
    1, 16, 17, -73,
    1, 17, 17, 12,
    2, 0, 0, 0,
    2, 0, 1, -83,
    2, 1, 2, 0,
    2, 1, 3, -83,
    2, 2, 4, 0,
    2, 2, 5, -83,
    2, 3, 6, 0,
    2, 3, 7, -83,
    2, 4, 8, 0,
    2, 4, 9, -83,
    2, 5, 10, 0,
    2, 5, 11, -83,
    2, 6, 12, 0,
    2, 6, 13, -83,
    2, 7, 14, 0,
    2, 7, 15, -83,
    2, 8, 16, 0,
    2, 8, 17, -83,
};

/* input_words: step, module, x0, x1, x2 */
#define INPUT_WORDS_ROWS 9
#define INPUT_WORDS_COLS 5
static const int16_t input_words[45] = {
    5, 0, -25, -20, -14,
    5, 1, -79, -80, -82,
    5, 2, 4, 3, 2,
    5, 3, 42, 43, 44,
    5, 4, -21, -16, -11,
    5, 5, -13, -13, -13,
    5, 6, 102, 102, 102,
    5, 7, 0, 0, 0,
    5, 8, 0, 0, 0,
};

/* layer_1: step, module, y0, y1 */
#define LAYER_1_ROWS 9
#define LAYER_1_COLS 4
static const int16_t layer_1[36] = {
    5, 0, -31, -84,
    5, 1, -56, -106,
    5, 2, -24, -74,
    5, 3, -8, -49,
    5, 4, -31, -84,
    5, 5, -31, -81,
    5, 6, 20, -4,
    5, 7, -24, -76,
    5, 8, -24, -76,
};

/* layer_2: step, module, y0, y1 */
#define LAYER_2_ROWS 9
#define LAYER_2_COLS 4
static const int16_t layer_2[36] = {
    5, 0, 16, -53,
    5, 1, 20, -59,
    5, 2, 16, -53,
    5, 3, 8, -46,
    5, 4, 16, -53,
    5, 5, 16, -53,
    5, 6, 0, -39,
    5, 7, 16, -53,
    5, 8, 16, -53,
};

/* layer_3: step, module, y0 */
#define LAYER_3_ROWS 9
#define LAYER_3_COLS 3
static const int16_t layer_3[27] = {
    5, 0, 49,
    5, 1, 53,
    5, 2, 49,
    5, 3, 46,
    5, 4, 49,
    5, 5, 49,
    5, 6, 39,
    5, 7, 49,
    5, 8, 49,
};

/* cycles: step, precondition, bus_1, layer_1, bus_2, layer_2, bus_3, layer_3, bus_out, postcondition, total */
#define CYCLES_ROWS 1
#define CYCLES_COLS 11
static const int32_t cycles[11] = {
    5, 1818, 27, 256, 18, 256, 18, 256, 9, 558, 3216,
};

/* counters: step, stage, saturations, wraps, clipped */
#define COUNTERS_ROWS 4
#define COUNTERS_COLS 5
static const int32_t counters[20] = {
    5, 0, 0, 0, 0,
    5, 1, 0, 0, 0,
    5, 2, 0, 0, 0,
    5, 3, 0, 0, 0,
};

#endif
