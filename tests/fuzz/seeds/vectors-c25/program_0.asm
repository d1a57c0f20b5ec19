; anticipator DSP program: 1701 code words, 737 table words in program memory, 208 data words
        SOVM
        LARP  1
        IDLE
        ; --- stage 0
        SPM   0
        LDPK  4
        ZALH  0x0200
        ADDS  0x0201
        SUBH  0x0202
        SUBS  0x0203
        LDPK  5
        SACH  0x028B
        SACL  0x028C
        LDPK  4
        ZALH  0x0202
        ADDS  0x0203
        SUBH  0x0204
        SUBS  0x0205
        LDPK  5
        SACH  0x028D
        SACL  0x028E
        LDPK  4
        ZALH  0x0204
        ADDS  0x0205
        SUBH  0x0206
        SUBS  0x0207
        LDPK  5
        SACH  0x028F
        SACL  0x0290
        ZALH  0x028B
        ADDS  0x028C
        ADD   0x02B3,1
        CALL  L946
        LDPK  5
        SACH  0x0295
        LT    0x0295
        MPY   0x02B0
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0236
        LDPK  5
        ZALH  0x028D
        ADDS  0x028E
        ADD   0x02B3,1
        CALL  L946
        LDPK  5
        SACH  0x0296
        LT    0x0296
        MPY   0x02B0
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0237
        LDPK  5
        ZALH  0x028F
        ADDS  0x0290
        ADD   0x02B3,1
        CALL  L946
        LDPK  5
        SACH  0x0297
        LT    0x0297
        MPY   0x02B0
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0238
        CALL  L1119
        ; --- stage 4
        SPM   0
        LDPK  4
        LT    0x0261
        LDPK  5
        MPY   0x02B1
        PAC
        ADD   0x02B3,13
        RPTK  13
        SFR
        LDPK  4
        ADDH  0x0200
        ADDS  0x0201
        SACH  0x0224
        SACL  0x0225
        ; --- stage 0
        SPM   0
        ZALH  0x0200
        ADDS  0x0201
        SUBH  0x0202
        SUBS  0x0203
        LDPK  5
        SACH  0x028B
        SACL  0x028C
        LDPK  4
        ZALH  0x0202
        ADDS  0x0203
        SUBH  0x0204
        SUBS  0x0205
        LDPK  5
        SACH  0x028D
        SACL  0x028E
        LDPK  4
        ZALH  0x0204
        ADDS  0x0205
        SUBH  0x0206
        SUBS  0x0207
        LDPK  5
        SACH  0x028F
        SACL  0x0290
        LDPK  4
        ZALH  0x0206
        ADDS  0x0207
        SUBH  0x0208
        SUBS  0x0209
        LDPK  5
        SACH  0x0291
        SACL  0x0292
        ZALH  0x028B
        ADDS  0x028C
        SUBH  0x028D
        SUBS  0x028E
        CALL  L930
        LDPK  5
        SACH  0x0295
        LT    0x0295
        MPY   0x02B4
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0236
        LDPK  5
        ZALH  0x028D
        ADDS  0x028E
        SUBH  0x028F
        SUBS  0x0290
        CALL  L930
        LDPK  5
        SACH  0x0296
        LT    0x0296
        MPY   0x02B4
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0237
        LDPK  5
        ZALH  0x028F
        ADDS  0x0290
        SUBH  0x0291
        SUBS  0x0292
        CALL  L930
        LDPK  5
        SACH  0x0297
        LT    0x0297
        MPY   0x02B4
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0238
        CALL  L1119
        ; --- stage 4
        SPM   0
        LDPK  4
        LT    0x0261
        LDPK  5
        MPY   0x02B5
        PAC
        ADDH  0x02B7
        RPTK  17
        SFR
        ADDH  0x028B
        ADDS  0x028C
        SACH  0x02A1
        SACL  0x02A2
        LT    0x02B6
        MPYU  0x02A2
        PAC
        SACH  0x029F
        LAC   0x029F
        MPY   0x02A1
        APAC
        LDPK  4
        SACH  0x0226
        SACL  0x0227
        ; --- stage 0
        SPM   0
        ZALH  0x0200
        ADDS  0x0201
        SUBH  0x0202
        SUBS  0x0203
        LDPK  5
        SACH  0x028B
        SACL  0x028C
        LDPK  4
        ZALH  0x0202
        ADDS  0x0203
        SUBH  0x0204
        SUBS  0x0205
        LDPK  5
        SACH  0x028D
        SACL  0x028E
        LDPK  4
        ZALH  0x0204
        ADDS  0x0205
        SUBH  0x0206
        SUBS  0x0207
        LDPK  5
        SACH  0x028F
        SACL  0x0290
        LDPK  4
        ZALH  0x0206
        ADDS  0x0207
        SUBH  0x0208
        SUBS  0x0209
        LDPK  5
        SACH  0x0291
        SACL  0x0292
        LDPK  4
        ZALH  0x0208
        ADDS  0x0209
        SUBH  0x020A
        SUBS  0x020B
        LDPK  5
        SACH  0x0293
        SACL  0x0294
        ZALH  0x028B
        ADDS  0x028C
        SUBH  0x028D
        SUBS  0x028E
        SUBH  0x028D
        SUBS  0x028E
        ADDH  0x028F
        ADDS  0x0290
        CALL  L926
        LDPK  5
        SACH  0x0295
        LT    0x0295
        MPY   0x02B8
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0236
        LDPK  5
        ZALH  0x028D
        ADDS  0x028E
        SUBH  0x028F
        SUBS  0x0290
        SUBH  0x028F
        SUBS  0x0290
        ADDH  0x0291
        ADDS  0x0292
        CALL  L926
        LDPK  5
        SACH  0x0296
        LT    0x0296
        MPY   0x02B8
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0237
        LDPK  5
        ZALH  0x028F
        ADDS  0x0290
        SUBH  0x0291
        SUBS  0x0292
        SUBH  0x0291
        SUBS  0x0292
        ADDH  0x0293
        ADDS  0x0294
        CALL  L926
        LDPK  5
        SACH  0x0297
        LT    0x0297
        MPY   0x02B8
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0238
        CALL  L1119
        ; --- stage 4
        SPM   0
        LDPK  4
        LT    0x0261
        LDPK  5
        MPY   0x02B9
        PAC
        ADDH  0x02BB
        RPTK  18
        SFR
        ADDH  0x028B
        ADDS  0x028C
        SUBH  0x028D
        SUBS  0x028E
        SACH  0x02A1
        SACL  0x02A2
        LT    0x02BA
        MPYU  0x02A2
        PAC
        SACH  0x029F
        LAC   0x029F
        MPY   0x02A1
        APAC
        LDPK  4
        SACH  0x0228
        SACL  0x0229
        ; --- stage 0
        SPM   0
        ZALH  0x020C
        ADDS  0x020D
        SUBH  0x020E
        SUBS  0x020F
        LDPK  5
        SACH  0x028B
        SACL  0x028C
        LDPK  4
        ZALH  0x020E
        ADDS  0x020F
        SUBH  0x0210
        SUBS  0x0211
        LDPK  5
        SACH  0x028D
        SACL  0x028E
        LDPK  4
        ZALH  0x0210
        ADDS  0x0211
        SUBH  0x0212
        SUBS  0x0213
        LDPK  5
        SACH  0x028F
        SACL  0x0290
        ZALH  0x028B
        ADDS  0x028C
        ADD   0x02B3,1
        CALL  L946
        LDPK  5
        SACH  0x0295
        LT    0x0295
        MPY   0x02BC
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0236
        LDPK  5
        ZALH  0x028D
        ADDS  0x028E
        ADD   0x02B3,1
        CALL  L946
        LDPK  5
        SACH  0x0296
        LT    0x0296
        MPY   0x02BC
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0237
        LDPK  5
        ZALH  0x028F
        ADDS  0x0290
        ADD   0x02B3,1
        CALL  L946
        LDPK  5
        SACH  0x0297
        LT    0x0297
        MPY   0x02BC
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0238
        CALL  L1119
        ; --- stage 4
        SPM   0
        LDPK  4
        LT    0x0261
        LDPK  5
        MPY   0x02BD
        PAC
        ADD   0x02B3,13
        RPTK  13
        SFR
        LDPK  4
        ADDH  0x020C
        ADDS  0x020D
        SACH  0x022A
        SACL  0x022B
        ; --- stage 0
        SPM   0
        ZALH  0x020C
        ADDS  0x020D
        SUBH  0x020E
        SUBS  0x020F
        LDPK  5
        SACH  0x028B
        SACL  0x028C
        LDPK  4
        ZALH  0x020E
        ADDS  0x020F
        SUBH  0x0210
        SUBS  0x0211
        LDPK  5
        SACH  0x028D
        SACL  0x028E
        LDPK  4
        ZALH  0x0210
        ADDS  0x0211
        SUBH  0x0212
        SUBS  0x0213
        LDPK  5
        SACH  0x028F
        SACL  0x0290
        LDPK  4
        ZALH  0x0212
        ADDS  0x0213
        SUBH  0x0214
        SUBS  0x0215
        LDPK  5
        SACH  0x0291
        SACL  0x0292
        ZALH  0x028B
        ADDS  0x028C
        SUBH  0x028D
        SUBS  0x028E
        CALL  L930
        LDPK  5
        SACH  0x0295
        LT    0x0295
        MPY   0x02BF
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0236
        LDPK  5
        ZALH  0x028D
        ADDS  0x028E
        SUBH  0x028F
        SUBS  0x0290
        CALL  L930
        LDPK  5
        SACH  0x0296
        LT    0x0296
        MPY   0x02BF
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0237
        LDPK  5
        ZALH  0x028F
        ADDS  0x0290
        SUBH  0x0291
        SUBS  0x0292
        CALL  L930
        LDPK  5
        SACH  0x0297
        LT    0x0297
        MPY   0x02BF
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0238
        CALL  L1119
        ; --- stage 4
        SPM   0
        LDPK  4
        LT    0x0261
        LDPK  5
        MPY   0x02C0
        PAC
        ADDH  0x02B7
        RPTK  17
        SFR
        ADDH  0x028B
        ADDS  0x028C
        SACH  0x02A1
        SACL  0x02A2
        LT    0x02C1
        MPYU  0x02A2
        PAC
        SACH  0x029F
        LAC   0x029F
        MPY   0x02A1
        APAC
        LDPK  4
        SACH  0x022C
        SACL  0x022D
        ; --- stage 0
        SPM   0
        ZALH  0x020C
        ADDS  0x020D
        SUBH  0x020E
        SUBS  0x020F
        LDPK  5
        SACH  0x028B
        SACL  0x028C
        LDPK  4
        ZALH  0x020E
        ADDS  0x020F
        SUBH  0x0210
        SUBS  0x0211
        LDPK  5
        SACH  0x028D
        SACL  0x028E
        LDPK  4
        ZALH  0x0210
        ADDS  0x0211
        SUBH  0x0212
        SUBS  0x0213
        LDPK  5
        SACH  0x028F
        SACL  0x0290
        LDPK  4
        ZALH  0x0212
        ADDS  0x0213
        SUBH  0x0214
        SUBS  0x0215
        LDPK  5
        SACH  0x0291
        SACL  0x0292
        LDPK  4
        ZALH  0x0214
        ADDS  0x0215
        SUBH  0x0216
        SUBS  0x0217
        LDPK  5
        SACH  0x0293
        SACL  0x0294
        ZALH  0x028B
        ADDS  0x028C
        SUBH  0x028D
        SUBS  0x028E
        SUBH  0x028D
        SUBS  0x028E
        ADDH  0x028F
        ADDS  0x0290
        CALL  L926
        LDPK  5
        SACH  0x0295
        LT    0x0295
        MPY   0x02C2
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0236
        LDPK  5
        ZALH  0x028D
        ADDS  0x028E
        SUBH  0x028F
        SUBS  0x0290
        SUBH  0x028F
        SUBS  0x0290
        ADDH  0x0291
        ADDS  0x0292
        CALL  L926
        LDPK  5
        SACH  0x0296
        LT    0x0296
        MPY   0x02C2
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0237
        LDPK  5
        ZALH  0x028F
        ADDS  0x0290
        SUBH  0x0291
        SUBS  0x0292
        SUBH  0x0291
        SUBS  0x0292
        ADDH  0x0293
        ADDS  0x0294
        CALL  L926
        LDPK  5
        SACH  0x0297
        LT    0x0297
        MPY   0x02C2
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0238
        CALL  L1119
        ; --- stage 4
        SPM   0
        LDPK  4
        LT    0x0261
        LDPK  5
        MPY   0x02C3
        PAC
        ADDH  0x02BB
        RPTK  18
        SFR
        ADDH  0x028B
        ADDS  0x028C
        SUBH  0x028D
        SUBS  0x028E
        SACH  0x02A1
        SACL  0x02A2
        LT    0x02C4
        MPYU  0x02A2
        PAC
        SACH  0x029F
        LAC   0x029F
        MPY   0x02A1
        APAC
        LDPK  4
        SACH  0x022E
        SACL  0x022F
        ; --- stage 0
        SPM   0
        ZALH  0x0218
        ADDS  0x0219
        SUBH  0x021A
        SUBS  0x021B
        LDPK  5
        SACH  0x028B
        SACL  0x028C
        LDPK  4
        ZALH  0x021A
        ADDS  0x021B
        SUBH  0x021C
        SUBS  0x021D
        LDPK  5
        SACH  0x028D
        SACL  0x028E
        LDPK  4
        ZALH  0x021C
        ADDS  0x021D
        SUBH  0x021E
        SUBS  0x021F
        LDPK  5
        SACH  0x028F
        SACL  0x0290
        ZALH  0x028B
        ADDS  0x028C
        CALL  L934
        LDPK  5
        SACH  0x0295
        LT    0x0295
        MPY   0x02C5
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0236
        LDPK  5
        ZALH  0x028D
        ADDS  0x028E
        CALL  L934
        LDPK  5
        SACH  0x0296
        LT    0x0296
        MPY   0x02C5
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0237
        LDPK  5
        ZALH  0x028F
        ADDS  0x0290
        CALL  L934
        LDPK  5
        SACH  0x0297
        LT    0x0297
        MPY   0x02C5
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0238
        CALL  L1119
        ; --- stage 4
        SPM   0
        LDPK  4
        LT    0x0261
        LDPK  5
        MPY   0x02C6
        PAC
        ADDH  0x02B3
        RPTK  16
        SFR
        LDPK  4
        ADDH  0x0218
        ADDS  0x0219
        SACH  0x0230
        SACL  0x0231
        ; --- stage 0
        SPM   0
        ZALH  0x0218
        ADDS  0x0219
        SUBH  0x021A
        SUBS  0x021B
        LDPK  5
        SACH  0x028B
        SACL  0x028C
        LDPK  4
        ZALH  0x021A
        ADDS  0x021B
        SUBH  0x021C
        SUBS  0x021D
        LDPK  5
        SACH  0x028D
        SACL  0x028E
        LDPK  4
        ZALH  0x021C
        ADDS  0x021D
        SUBH  0x021E
        SUBS  0x021F
        LDPK  5
        SACH  0x028F
        SACL  0x0290
        LDPK  4
        ZALH  0x021E
        ADDS  0x021F
        SUBH  0x0220
        SUBS  0x0221
        LDPK  5
        SACH  0x0291
        SACL  0x0292
        ZALH  0x028B
        ADDS  0x028C
        SUBH  0x028D
        SUBS  0x028E
        CALL  L926
        LDPK  5
        SACH  0x0295
        LT    0x0295
        MPY   0x02C8
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0236
        LDPK  5
        ZALH  0x028D
        ADDS  0x028E
        SUBH  0x028F
        SUBS  0x0290
        CALL  L926
        LDPK  5
        SACH  0x0296
        LT    0x0296
        MPY   0x02C8
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0237
        LDPK  5
        ZALH  0x028F
        ADDS  0x0290
        SUBH  0x0291
        SUBS  0x0292
        CALL  L926
        LDPK  5
        SACH  0x0297
        LT    0x0297
        MPY   0x02C8
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0238
        CALL  L1119
        ; --- stage 4
        SPM   0
        LDPK  4
        LT    0x0261
        LDPK  5
        MPY   0x02C9
        PAC
        ADDH  0x02BB
        RPTK  18
        SFR
        ADDH  0x028B
        ADDS  0x028C
        SACH  0x02A1
        SACL  0x02A2
        LT    0x02CA
        MPYU  0x02A2
        PAC
        SACH  0x029F
        LAC   0x029F
        MPY   0x02A1
        APAC
        LDPK  4
        SACH  0x0232
        SACL  0x0233
        ; --- stage 0
        SPM   0
        ZALH  0x0218
        ADDS  0x0219
        SUBH  0x021A
        SUBS  0x021B
        LDPK  5
        SACH  0x028B
        SACL  0x028C
        LDPK  4
        ZALH  0x021A
        ADDS  0x021B
        SUBH  0x021C
        SUBS  0x021D
        LDPK  5
        SACH  0x028D
        SACL  0x028E
        LDPK  4
        ZALH  0x021C
        ADDS  0x021D
        SUBH  0x021E
        SUBS  0x021F
        LDPK  5
        SACH  0x028F
        SACL  0x0290
        LDPK  4
        ZALH  0x021E
        ADDS  0x021F
        SUBH  0x0220
        SUBS  0x0221
        LDPK  5
        SACH  0x0291
        SACL  0x0292
        LDPK  4
        ZALH  0x0220
        ADDS  0x0221
        SUBH  0x0222
        SUBS  0x0223
        LDPK  5
        SACH  0x0293
        SACL  0x0294
        ZALH  0x028B
        ADDS  0x028C
        SUBH  0x028D
        SUBS  0x028E
        SUBH  0x028D
        SUBS  0x028E
        ADDH  0x028F
        ADDS  0x0290
        CALL  L926
        LDPK  5
        SACH  0x0295
        LT    0x0295
        MPY   0x02CB
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0236
        LDPK  5
        ZALH  0x028D
        ADDS  0x028E
        SUBH  0x028F
        SUBS  0x0290
        SUBH  0x028F
        SUBS  0x0290
        ADDH  0x0291
        ADDS  0x0292
        CALL  L926
        LDPK  5
        SACH  0x0296
        LT    0x0296
        MPY   0x02CB
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0237
        LDPK  5
        ZALH  0x028F
        ADDS  0x0290
        SUBH  0x0291
        SUBS  0x0292
        SUBH  0x0291
        SUBS  0x0292
        ADDH  0x0293
        ADDS  0x0294
        CALL  L926
        LDPK  5
        SACH  0x0297
        LT    0x0297
        MPY   0x02CB
        PAC
        ADD   0x02B3,13
        CALL  L994
        LDPK  4
        SACH  0x0238
        CALL  L1119
        ; --- stage 4
        SPM   0
        LDPK  4
        LT    0x0261
        LDPK  5
        MPY   0x02CC
        PAC
        ADDH  0x02BB
        RPTK  18
        SFR
        ADDH  0x028B
        ADDS  0x028C
        SUBH  0x028D
        SUBS  0x028E
        SACH  0x02A1
        SACL  0x02A2
        LT    0x02CD
        MPYU  0x02A2
        PAC
        SACH  0x029F
        LAC   0x029F
        MPY   0x02A1
        APAC
        LDPK  4
        SACH  0x0234
        SACL  0x0235
        IDLE
L926    SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
L930    SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
L934    SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
        SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
        SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
L946    SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
        SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
        SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
        SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
        SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
        SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
        SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
        SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
        SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
        SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
        SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
        SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
L994    SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
        SACH  0x02AB
        SACL  0x02AC
        ADDH  0x02AB
        ADDS  0x02AC
        RET
L1003   LDPK  5
        SACH  0x029A
        ABS
        SACH  0x0298
        SACL  0x0299
        BLZ   L1029
        RPTK  8
        SFR
        SACH  0x02A3,1
        SACL  0x029D,1
        LAC   0x02A3
        ADD   0x02AE
        TBLR  0x029B
        ADDK  1
        TBLR  0x029C
        LAC   0x029C
        SUB   0x029B
        SACL  0x029E
        LT    0x029D
        MPYU  0x029E
        PAC
        ADD   0x02B3,15
        SACH  0x029F
        LAC   0x029F
        ADD   0x029B
        B     L1030
L1029   LAC   0x02AF
L1030   SACL  0x02A0
        LAC   0x029A
        BGEZ  L1036
        LAC   0x02A0
        NEG
        RET
L1036   LAC   0x02A0
        RET
L1038   LDPK  5
        SACH  0x029A
        ABS
        SACH  0x0298
        SACL  0x0299
        BLZ   L1070
        SUBH  0x02CE
        SUBS  0x02CF
        BGEZ  L1070
        ZALH  0x0298
        ADDS  0x0299
        RPTK  3
        SFR
        SACH  0x02A3,1
        SACL  0x029D,1
        LAC   0x02A3
        ADD   0x02AE
        TBLR  0x029B
        ADDK  1
        TBLR  0x029C
        LAC   0x029C
        SUB   0x029B
        SACL  0x029E
        SPM   0
        LT    0x029D
        MPYU  0x029E
        PAC
        ADD   0x02B3,15
        SACH  0x029F
        LAC   0x029F
        ADD   0x029B
        B     L1071
L1070   LAC   0x02AF
L1071   SACL  0x02A0
        LAC   0x029A
        BGEZ  L1077
        LAC   0x02A0
        NEG
        RET
L1077   LAC   0x02A0
        RET
L1079   SACH  0x029A
        ABS
        SACH  0x0298
        SACL  0x0299
        BLZ   L1110
        SUBH  0x02CE
        SUBS  0x02CF
        BGEZ  L1110
        ZALH  0x0298
        ADDS  0x0299
        RPTK  3
        SFR
        SACH  0x02A3,1
        SACL  0x029D,1
        LAC   0x02A3
        ADD   0x02AE
        TBLR  0x029B
        ADDK  1
        TBLR  0x029C
        LAC   0x029C
        SUB   0x029B
        SACL  0x029E
        SPM   0
        LT    0x029D
        MPYU  0x029E
        PAC
        ADD   0x02B3,15
        SACH  0x029F
        LAC   0x029F
        ADD   0x029B
        B     L1111
L1110   LAC   0x02AF
L1111   SACL  0x02A0
        LAC   0x029A
        BGEZ  L1117
        LAC   0x02A0
        NEG
        RET
L1117   LAC   0x02A0
        RET
L1119   ; --- stage 1
        SPM   0
        LAC   0x0262,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x0121,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x0239
        LAC   0x0263,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x0124,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x023A
        LAC   0x0264,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x0127,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x023B
        LAC   0x0265,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x012A,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x023C
        LAC   0x0266,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x012D,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x023D
        LAC   0x0267,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x0130,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x023E
        LAC   0x0268,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x0133,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x023F
        LAC   0x0269,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x0136,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x0240
        LAC   0x026A,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x0139,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x0241
        LAC   0x026B,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x013C,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x0242
        LAC   0x026C,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x013F,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x0243
        LAC   0x026D,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x0142,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x0244
        LAC   0x026E,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x0145,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x0245
        LAC   0x026F,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x0148,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x0246
        LAC   0x0270,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x014B,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x0247
        LAC   0x0271,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x014E,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x0248
        LAC   0x0272,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x0151,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x0249
        LAC   0x0273,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x0154,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x024A
        LAC   0x0274,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x0157,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x024B
        LAC   0x0275,14
        MPYK  0
        LRLK  AR1,0x0236
        RPTK  2
        MAC   0x015A,*+
        APAC
        CALL  L1003
        LDPK  4
        SACL  0x024C
        ; --- stage 2
        SPM   3
        LAC   0x0276,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x015D,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x024D
        SPM   3
        LAC   0x0277,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x0171,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x024E
        SPM   3
        LAC   0x0278,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x0185,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x024F
        SPM   3
        LAC   0x0279,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x0199,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x0250
        SPM   3
        LAC   0x027A,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x01AD,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x0251
        SPM   3
        LAC   0x027B,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x01C1,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x0252
        SPM   3
        LAC   0x027C,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x01D5,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x0253
        SPM   3
        LAC   0x027D,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x01E9,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x0254
        SPM   3
        LAC   0x027E,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x01FD,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x0255
        SPM   3
        LAC   0x027F,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x0211,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x0256
        SPM   3
        LDPK  5
        LAC   0x0280,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x0225,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x0257
        SPM   3
        LDPK  5
        LAC   0x0281,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x0239,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x0258
        SPM   3
        LDPK  5
        LAC   0x0282,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x024D,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x0259
        SPM   3
        LDPK  5
        LAC   0x0283,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x0261,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x025A
        SPM   3
        LDPK  5
        LAC   0x0284,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x0275,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x025B
        SPM   3
        LDPK  5
        LAC   0x0285,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x0289,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x025C
        SPM   3
        LDPK  5
        LAC   0x0286,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x029D,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x025D
        SPM   3
        LDPK  5
        LAC   0x0287,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x02B1,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x025E
        SPM   3
        LDPK  5
        LAC   0x0288,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x02C5,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x025F
        SPM   3
        LDPK  5
        LAC   0x0289,9
        MPYK  0
        LRLK  AR1,0x0239
        RPTK  19
        MAC   0x02D9,*+
        APAC
        CALL  L1038
        LDPK  4
        SACL  0x0260
        ; --- stage 3
        SPM   3
        LDPK  5
        LAC   0x028A,9
        MPYK  0
        LRLK  AR1,0x024D
        RPTK  19
        MAC   0x02ED,*+
        APAC
        CALL  L1079
        LDPK  4
        SACL  0x0261
        RET
