/* Golden vectors of TI TMS320C25, written by anticipator. Each array is its CSV
   table row-major (columns as in the CSV header). Do not edit: regenerate. */
#ifndef ANTICIPATOR_VECTORS_H
#define ANTICIPATOR_VECTORS_H
#include <stdint.h>

/* The modes and constants no table holds (also in manifest.json, config.chip). */
#define MODE_OVERFLOW_SATURATE 0
#define MODE_OVERFLOW_WRAP 1
/* overflow: Saturate (dsp.overflow: every accumulator add saturates (OVM = 1) or wraps (OVM = 0)) */
#define MODE_OVERFLOW MODE_OVERFLOW_SATURATE
#define MODE_ROUNDING_TRUNCATE 0
#define MODE_ROUNDING_ROUND_HALF_UP 1
/* rounding: RoundHalfUp (dsp.rounding of every narrowing store) */
#define MODE_ROUNDING MODE_ROUNDING_ROUND_HALF_UP
#define MODE_DIVISION_RECIPROCAL 0
#define MODE_DIVISION_SUBC 1
/* division: Reciprocal (dsp.division: Reciprocal, modules.csv recip = round_even((2^recip_frac) / tau); Subc, recip = the divisor round_even(tau * (2^recip_frac))) */
#define MODE_DIVISION MODE_DIVISION_RECIPROCAL
/* 1: modules.csv recip holds the SUBC divisor; 0: the reciprocal */
#define MODULES_RECIP_IS_DIVISOR 0
/* samples.csv and image_inputs.csv hold round(p * 2^SAMPLE_FRAC_BITS) */
#define SAMPLE_FRAC_BITS 12
/* program.img: the step's program address (manifest io.entry) */
#define IMAGE_ENTRY 314

/* formats: layer, inputs, outputs, input_frac, weight_frac, product_shift, bias_shift, acc_frac, index_shift */
#define FORMATS_ROWS 3
#define FORMATS_COLS 9
static const int32_t formats[27] = {
    1, 3, 2, 14, 14, 0, 14, 28, 24,
    2, 2, 2, 15, 15, 0, 15, 30, 26,
    3, 2, 1, 15, 14, 0, 15, 29, 25,
};

/* weights_l1: unit, input, weight */
#define WEIGHTS_L1_ROWS 6
#define WEIGHTS_L1_COLS 3
static const int16_t weights_l1[18] = {
    0, 0, 8181,
    0, 1, -4888,
    0, 2, 11103,
    1, 0, 12430,
    1, 1, -4012,
    1, 2, 18309,
};

/* biases_l1: unit, bias */
#define BIASES_L1_ROWS 2
#define BIASES_L1_COLS 2
static const int16_t biases_l1[4] = {
    0, -6595,
    1, -22227,
};

/* weights_l2: unit, input, weight */
#define WEIGHTS_L2_ROWS 4
#define WEIGHTS_L2_COLS 3
static const int16_t weights_l2[12] = {
    0, 0, 8309,
    0, 1, -18693,
    1, 0, 17798,
    1, 1, 3061,
};

/* biases_l2: unit, bias */
#define BIASES_L2_ROWS 2
#define BIASES_L2_COLS 2
static const int16_t biases_l2[4] = {
    0, -1556,
    1, -22744,
};

/* weights_l3: unit, input, weight */
#define WEIGHTS_L3_ROWS 2
#define WEIGHTS_L3_COLS 3
static const int16_t weights_l3[6] = {
    0, 0, -13,
    0, 1, -21291,
};

/* biases_l3: unit, bias */
#define BIASES_L3_ROWS 1
#define BIASES_L3_COLS 2
static const int16_t biases_l3[2] = {
    0, 4209,
};

/* sigmoid_table: index, value */
#define SIGMOID_TABLE_ROWS 257
#define SIGMOID_TABLE_COLS 2
static const int16_t sigmoid_table[514] = {
    0, 0,
    1, 1024,
    2, 2045,
    3, 3063,
    4, 4075,
    5, 5079,
    6, 6073,
    7, 7056,
    8, 8025,
    9, 8980,
    10, 9919,
    11, 10840,
    12, 11743,
    13, 12625,
    14, 13486,
    15, 14326,
    16, 15143,
    17, 15936,
    18, 16706,
    19, 17452,
    20, 18173,
    21, 18870,
    22, 19542,
    23, 20189,
    24, 20813,
    25, 21411,
    26, 21986,
    27, 22538,
    28, 23066,
    29, 23571,
    30, 24054,
    31, 24516,
    32, 24956,
    33, 25376,
    34, 25776,
    35, 26157,
    36, 26519,
    37, 26864,
    38, 27191,
    39, 27502,
    40, 27797,
    41, 28076,
    42, 28341,
    43, 28592,
    44, 28830,
    45, 29055,
    46, 29268,
    47, 29470,
    48, 29660,
    49, 29840,
    50, 30010,
    51, 30170,
    52, 30322,
    53, 30465,
    54, 30600,
    55, 30727,
    56, 30847,
    57, 30960,
    58, 31067,
    59, 31167,
    60, 31262,
    61, 31351,
    62, 31435,
    63, 31515,
    64, 31589,
    65, 31659,
    66, 31726,
    67, 31788,
    68, 31846,
    69, 31901,
    70, 31953,
    71, 32002,
    72, 32048,
    73, 32091,
    74, 32132,
    75, 32170,
    76, 32206,
    77, 32240,
    78, 32271,
    79, 32301,
    80, 32329,
    81, 32356,
    82, 32381,
    83, 32404,
    84, 32426,
    85, 32447,
    86, 32466,
    87, 32484,
    88, 32501,
    89, 32517,
    90, 32532,
    91, 32547,
    92, 32560,
    93, 32573,
    94, 32584,
    95, 32596,
    96, 32606,
    97, 32616,
    98, 32625,
    99, 32634,
    100, 32642,
    101, 32649,
    102, 32657,
    103, 32663,
    104, 32670,
    105, 32676,
    106, 32681,
    107, 32686,
    108, 32691,
    109, 32696,
    110, 32700,
    111, 32704,
    112, 32708,
    113, 32712,
    114, 32715,
    115, 32718,
    116, 32721,
    117, 32724,
    118, 32727,
    119, 32729,
    120, 32732,
    121, 32734,
    122, 32736,
    123, 32738,
    124, 32740,
    125, 32741,
    126, 32743,
    127, 32745,
    128, 32746,
    129, 32747,
    130, 32749,
    131, 32750,
    132, 32751,
    133, 32752,
    134, 32753,
    135, 32754,
    136, 32755,
    137, 32755,
    138, 32756,
    139, 32757,
    140, 32758,
    141, 32758,
    142, 32759,
    143, 32759,
    144, 32760,
    145, 32760,
    146, 32761,
    147, 32761,
    148, 32762,
    149, 32762,
    150, 32762,
    151, 32763,
    152, 32763,
    153, 32763,
    154, 32764,
    155, 32764,
    156, 32764,
    157, 32764,
    158, 32765,
    159, 32765,
    160, 32765,
    161, 32765,
    162, 32765,
    163, 32766,
    164, 32766,
    165, 32766,
    166, 32766,
    167, 32766,
    168, 32766,
    169, 32766,
    170, 32766,
    171, 32767,
    172, 32767,
    173, 32767,
    174, 32767,
    175, 32767,
    176, 32767,
    177, 32767,
    178, 32767,
    179, 32767,
    180, 32767,
    181, 32767,
    182, 32767,
    183, 32767,
    184, 32767,
    185, 32767,
    186, 32767,
    187, 32767,
    188, 32767,
    189, 32767,
    190, 32767,
    191, 32767,
    192, 32767,
    193, 32767,
    194, 32767,
    195, 32767,
    196, 32767,
    197, 32767,
    198, 32767,
    199, 32767,
    200, 32767,
    201, 32767,
    202, 32767,
    203, 32767,
    204, 32767,
    205, 32767,
    206, 32767,
    207, 32767,
    208, 32767,
    209, 32767,
    210, 32767,
    211, 32767,
    212, 32767,
    213, 32767,
    214, 32767,
    215, 32767,
    216, 32767,
    217, 32767,
    218, 32767,
    219, 32767,
    220, 32767,
    221, 32767,
    222, 32767,
    223, 32767,
    224, 32767,
    225, 32767,
    226, 32767,
    227, 32767,
    228, 32767,
    229, 32767,
    230, 32767,
    231, 32767,
    232, 32767,
    233, 32767,
    234, 32767,
    235, 32767,
    236, 32767,
    237, 32767,
    238, 32767,
    239, 32767,
    240, 32767,
    241, 32767,
    242, 32767,
    243, 32767,
    244, 32767,
    245, 32767,
    246, 32767,
    247, 32767,
    248, 32767,
    249, 32767,
    250, 32767,
    251, 32767,
    252, 32767,
    253, 32767,
    254, 32767,
    255, 32767,
    256, 32767,
};

/* modules: module, dof, quantity, diff_shift, scale, scale_frac, rho, rho_frac, post_shift, recip, recip_frac, out_frac */
#define MODULES_ROWS 9
#define MODULES_COLS 12
static const int32_t modules[108] = {
    0, 0, 0, 2, 18453, 14, 29094, 11, 14, 0, 0, 12,
    1, 0, 1, -2, 16701, 14, 32146, 15, 18, 25600, 10, 6,
    2, 0, 2, -3, 20480, 14, 26214, 16, 19, 20000, 5, 1,
    3, 1, 0, 2, 18465, 14, 29075, 11, 14, 0, 0, 12,
    4, 1, 1, -2, 16690, 14, 32167, 15, 18, 25600, 10, 6,
    5, 1, 2, -3, 20480, 14, 26214, 16, 19, 20000, 5, 1,
    6, 2, 0, -1, 21845, 14, 24576, 14, 17, 0, 0, 12,
    7, 2, 1, -3, 22756, 14, 23593, 16, 19, 25600, 10, 6,
    8, 2, 2, -3, 22756, 14, 23593, 16, 19, 20000, 5, 1,
};

/* samples: step, dof, s0, s1, s2, s3, s4, s5 */
#define SAMPLES_ROWS 3
#define SAMPLES_COLS 8
static const int32_t samples[24] = {
    5, 0, 787207, 798644, 807602, 814034, 817907, 819200,
    5, 1, 99447, 80560, 61007, 40952, 20561, 0,
    5, 2, 24576, 19661, 14746, 9830, 4915, 0,
};

/* precondition: step, module, d0, d1, d2, x0, x1, x2 */
#define PRECONDITION_ROWS 9
#define PRECONDITION_COLS 8
static const int16_t precondition[72] = {
    5, 0, -2859, -2239, -1608, -3220, -2522, -1811,
    5, 1, -9916, -10104, -10236, -10108, -10299, -10434,
    5, 2, 376, 264, 168, 470, 330, 210,
    5, 3, 4722, 4888, 5014, 5322, 5509, 5651,
    5, 4, -2664, -2008, -1344, -2714, -2046, -1369,
    5, 5, -1312, -1328, -1328, -1640, -1660, -1660,
    5, 6, 9830, 9830, 9832, 13106, 13106, 13109,
    5, 7, 0, -8, 8, 0, -11, 11,
    5, 8, 8, -16, 8, 11, -22, 11,
};

/* layer_1: step, module, y0, y1 */
#define LAYER_1_ROWS 9
#define LAYER_1_COLS 4
static const int16_t layer_1[36] = {
    5, 0, -8478, -21678,
    5, 1, -14550, -27228,
    5, 2, -6239, -19009,
    5, 3, -1749, -12549,
    5, 4, -8095, -21244,
    5, 5, -7885, -21014,
    5, 6, 4886, -844,
    5, 7, -6496, -19335,
    5, 8, -6487, -19327,
};

/* layer_2: step, module, y0, y1 */
#define LAYER_2_ROWS 9
#define LAYER_2_COLS 4
static const int16_t layer_2[36] = {
    5, 0, 4305, -13774,
    5, 1, 5102, -15307,
    5, 2, 3835, -13165,
    5, 3, 2574, -11868,
    5, 4, 4231, -13672,
    5, 5, 4193, -13616,
    5, 6, 82, -9776,
    5, 7, 3894, -13236,
    5, 8, 3893, -13234,
};

/* layer_3: step, module, y0 */
#define LAYER_3_ROWS 9
#define LAYER_3_COLS 3
static const int16_t layer_3[27] = {
    5, 0, 12491,
    5, 1, 13332,
    5, 2, 12151,
    5, 3, 11418,
    5, 4, 12434,
    5, 5, 12403,
    5, 6, 10208,
    5, 7, 12190,
    5, 8, 12189,
};

/* outputs: step, module, value */
#define OUTPUTS_ROWS 9
#define OUTPUTS_COLS 3
static const int32_t outputs[27] = {
    5, 0, 809388,
    5, 1, -3829,
    5, 2, -571,
    5, 3, 119709,
    5, 4, 7973,
    5, 5, -15,
    5, 6, 26490,
    5, 7, 2134,
    5, 8, 167,
};

/* cycles: step, precondition, layer_1, layer_2, layer_3, postcondition, total */
#define CYCLES_ROWS 1
#define CYCLES_COLS 7
static const int32_t cycles[7] = {
    5, 1222, 639, 657, 342, 218, 3078,
};

/* counters: step, stage, saturations, wraps, clipped */
#define COUNTERS_ROWS 5
#define COUNTERS_COLS 5
static const int32_t counters[25] = {
    5, 0, 0, 0, 0,
    5, 1, 0, 0, 0,
    5, 2, 0, 0, 0,
    5, 3, 0, 0, 0,
    5, 4, 0, 0, 0,
};

/* image_inputs: step, d0_s0_hi, d0_s0_lo, d0_s1_hi, d0_s1_lo, d0_s2_hi, d0_s2_lo, d0_s3_hi, d0_s3_lo, d0_s4_hi, d0_s4_lo, d0_s5_hi, d0_s5_lo, d1_s0_hi, d1_s0_lo, d1_s1_hi, d1_s1_lo, d1_s2_hi, d1_s2_lo, d1_s3_hi, d1_s3_lo, d1_s4_hi, d1_s4_lo, d1_s5_hi, d1_s5_lo, d2_s0_hi, d2_s0_lo, d2_s1_hi, d2_s1_lo, d2_s2_hi, d2_s2_lo, d2_s3_hi, d2_s3_lo, d2_s4_hi, d2_s4_lo, d2_s5_hi, d2_s5_lo */
#define IMAGE_INPUTS_ROWS 1
#define IMAGE_INPUTS_COLS 37
static const int16_t image_inputs[37] = {
    5, 12, 775, 12, 12212, 12, 21170, 12, 27602, 12, 31475, 12, -32768, 1, -31625, 1, 15024, 0, -4529, 0, -24584, 0, 20561, 0, 0, 0, 24576, 0, 19661, 0, 14746, 0, 9830, 0, 4915, 0, 0,
};

/* image_outputs: step, m0_hi, m0_lo, m1_hi, m1_lo, m2_hi, m2_lo, m3_hi, m3_lo, m4_hi, m4_lo, m5_hi, m5_lo, m6_hi, m6_lo, m7_hi, m7_lo, m8_hi, m8_lo */
#define IMAGE_OUTPUTS_ROWS 1
#define IMAGE_OUTPUTS_COLS 19
static const int16_t image_outputs[19] = {
    5, 12, 22956, -1, -3829, -1, -571, 1, -11363, 0, 7973, -1, -15, 0, 26490, 0, 2134, 0, 167,
};

#endif
