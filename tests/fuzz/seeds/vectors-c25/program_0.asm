; anticipator DSP program: 1200 code words, 270 table words in program memory, 374 data words
        SOVM
        LARP  1
        LRLK  AR1,0x0299
        LACK  32
        RPTK  255
        TBLR  *+
        ADDK  255
        ADDK  1
        RPTK  1
        TBLR  *+
        IDLE
        ; --- stage 0
        SPM   0
        LDPK  4
        ZALH  0x0200
        ADDS  0x0201
        SUBH  0x0202
        SUBS  0x0203
        ADD   0x0248,1
        CALL  L900
        LDPK  4
        SACL  0x0240
        LT    0x0240
        MPY   0x0246
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0280
        LDPK  4
        ZALH  0x0202
        ADDS  0x0203
        SUBH  0x0204
        SUBS  0x0205
        ADD   0x0248,1
        CALL  L900
        LDPK  4
        SACL  0x0241
        LT    0x0241
        MPY   0x0246
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0281
        LDPK  4
        ZALH  0x0204
        ADDS  0x0205
        SUBH  0x0206
        SUBS  0x0207
        ADD   0x0248,1
        CALL  L900
        LDPK  4
        SACL  0x0242
        LT    0x0242
        MPY   0x0246
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0282
        CALL  L940
        ; --- stage 4
        SPM   0
        LDPK  5
        LT    0x0287
        LDPK  4
        MPY   0x0247
        PAC
        ADD   0x0248,13
        RPTK  13
        SFR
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
        SACH  0x0236
        SACL  0x0237
        ZALH  0x0202
        ADDS  0x0203
        SUBH  0x0204
        SUBS  0x0205
        SACH  0x0238
        SACL  0x0239
        ZALH  0x0204
        ADDS  0x0205
        SUBH  0x0206
        SUBS  0x0207
        SACH  0x023A
        SACL  0x023B
        ZALH  0x0206
        ADDS  0x0207
        SUBH  0x0208
        SUBS  0x0209
        SACH  0x023C
        SACL  0x023D
        ZALH  0x0236
        ADDS  0x0237
        SUBH  0x0238
        SUBS  0x0239
        CALL  L860
        LDPK  4
        SACL  0x0240
        LT    0x0240
        MPY   0x0249
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0280
        LDPK  4
        ZALH  0x0238
        ADDS  0x0239
        SUBH  0x023A
        SUBS  0x023B
        CALL  L860
        LDPK  4
        SACL  0x0241
        LT    0x0241
        MPY   0x0249
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0281
        LDPK  4
        ZALH  0x023A
        ADDS  0x023B
        SUBH  0x023C
        SUBS  0x023D
        CALL  L860
        LDPK  4
        SACL  0x0242
        LT    0x0242
        MPY   0x0249
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0282
        CALL  L940
        ; --- stage 4
        SPM   0
        LDPK  5
        LT    0x0287
        LDPK  4
        MPY   0x024A
        PAC
        ADDH  0x024C
        SACH  0x0243
        LAC   0x0243,14
        SACH  0x0243
        LAC   0x0243
        ADDH  0x0236
        ADDS  0x0237
        SACH  0x0244
        SACL  0x0245
        LT    0x024B
        MPYU  0x0245
        PAC
        SACH  0x0243
        LAC   0x0243
        MPY   0x0244
        APAC
        SACH  0x0226
        SACL  0x0227
        ; --- stage 0
        SPM   0
        ZALH  0x0200
        ADDS  0x0201
        SUBH  0x0202
        SUBS  0x0203
        SACH  0x0236
        SACL  0x0237
        ZALH  0x0202
        ADDS  0x0203
        SUBH  0x0204
        SUBS  0x0205
        SACH  0x0238
        SACL  0x0239
        ZALH  0x0204
        ADDS  0x0205
        SUBH  0x0206
        SUBS  0x0207
        SACH  0x023A
        SACL  0x023B
        ZALH  0x0206
        ADDS  0x0207
        SUBH  0x0208
        SUBS  0x0209
        SACH  0x023C
        SACL  0x023D
        ZALH  0x0208
        ADDS  0x0209
        SUBH  0x020A
        SUBS  0x020B
        SACH  0x023E
        SACL  0x023F
        ZALH  0x0236
        ADDS  0x0237
        SUBH  0x0238
        SUBS  0x0239
        SUBH  0x0238
        SUBS  0x0239
        ADDH  0x023A
        ADDS  0x023B
        CALL  L840
        LDPK  4
        SACL  0x0240
        LT    0x0240
        MPY   0x024D
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0280
        LDPK  4
        ZALH  0x0238
        ADDS  0x0239
        SUBH  0x023A
        SUBS  0x023B
        SUBH  0x023A
        SUBS  0x023B
        ADDH  0x023C
        ADDS  0x023D
        CALL  L840
        LDPK  4
        SACL  0x0241
        LT    0x0241
        MPY   0x024D
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0281
        LDPK  4
        ZALH  0x023A
        ADDS  0x023B
        SUBH  0x023C
        SUBS  0x023D
        SUBH  0x023C
        SUBS  0x023D
        ADDH  0x023E
        ADDS  0x023F
        CALL  L840
        LDPK  4
        SACL  0x0242
        LT    0x0242
        MPY   0x024D
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0282
        CALL  L940
        ; --- stage 4
        SPM   0
        LDPK  5
        LT    0x0287
        LDPK  4
        MPY   0x024E
        PAC
        ADDH  0x0250
        SACH  0x0243
        LAC   0x0243,13
        SACH  0x0243
        LAC   0x0243
        ADDH  0x0236
        ADDS  0x0237
        SUBH  0x0238
        SUBS  0x0239
        SACH  0x0244
        SACL  0x0245
        LT    0x024F
        MPYU  0x0245
        PAC
        SACH  0x0243
        LAC   0x0243
        MPY   0x0244
        APAC
        SACH  0x0228
        SACL  0x0229
        ; --- stage 0
        SPM   0
        ZALH  0x020C
        ADDS  0x020D
        SUBH  0x020E
        SUBS  0x020F
        ADD   0x0248,1
        CALL  L900
        LDPK  4
        SACL  0x0240
        LT    0x0240
        MPY   0x0251
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0280
        LDPK  4
        ZALH  0x020E
        ADDS  0x020F
        SUBH  0x0210
        SUBS  0x0211
        ADD   0x0248,1
        CALL  L900
        LDPK  4
        SACL  0x0241
        LT    0x0241
        MPY   0x0251
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0281
        LDPK  4
        ZALH  0x0210
        ADDS  0x0211
        SUBH  0x0212
        SUBS  0x0213
        ADD   0x0248,1
        CALL  L900
        LDPK  4
        SACL  0x0242
        LT    0x0242
        MPY   0x0251
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0282
        CALL  L940
        ; --- stage 4
        SPM   0
        LDPK  5
        LT    0x0287
        LDPK  4
        MPY   0x0252
        PAC
        ADD   0x0248,13
        RPTK  13
        SFR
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
        SACH  0x0236
        SACL  0x0237
        ZALH  0x020E
        ADDS  0x020F
        SUBH  0x0210
        SUBS  0x0211
        SACH  0x0238
        SACL  0x0239
        ZALH  0x0210
        ADDS  0x0211
        SUBH  0x0212
        SUBS  0x0213
        SACH  0x023A
        SACL  0x023B
        ZALH  0x0212
        ADDS  0x0213
        SUBH  0x0214
        SUBS  0x0215
        SACH  0x023C
        SACL  0x023D
        ZALH  0x0236
        ADDS  0x0237
        SUBH  0x0238
        SUBS  0x0239
        CALL  L860
        LDPK  4
        SACL  0x0240
        LT    0x0240
        MPY   0x0253
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0280
        LDPK  4
        ZALH  0x0238
        ADDS  0x0239
        SUBH  0x023A
        SUBS  0x023B
        CALL  L860
        LDPK  4
        SACL  0x0241
        LT    0x0241
        MPY   0x0253
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0281
        LDPK  4
        ZALH  0x023A
        ADDS  0x023B
        SUBH  0x023C
        SUBS  0x023D
        CALL  L860
        LDPK  4
        SACL  0x0242
        LT    0x0242
        MPY   0x0253
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0282
        CALL  L940
        ; --- stage 4
        SPM   0
        LDPK  5
        LT    0x0287
        LDPK  4
        MPY   0x0254
        PAC
        ADDH  0x024C
        SACH  0x0243
        LAC   0x0243,14
        SACH  0x0243
        LAC   0x0243
        ADDH  0x0236
        ADDS  0x0237
        SACH  0x0244
        SACL  0x0245
        LT    0x024B
        MPYU  0x0245
        PAC
        SACH  0x0243
        LAC   0x0243
        MPY   0x0244
        APAC
        SACH  0x022C
        SACL  0x022D
        ; --- stage 0
        SPM   0
        ZALH  0x020C
        ADDS  0x020D
        SUBH  0x020E
        SUBS  0x020F
        SACH  0x0236
        SACL  0x0237
        ZALH  0x020E
        ADDS  0x020F
        SUBH  0x0210
        SUBS  0x0211
        SACH  0x0238
        SACL  0x0239
        ZALH  0x0210
        ADDS  0x0211
        SUBH  0x0212
        SUBS  0x0213
        SACH  0x023A
        SACL  0x023B
        ZALH  0x0212
        ADDS  0x0213
        SUBH  0x0214
        SUBS  0x0215
        SACH  0x023C
        SACL  0x023D
        ZALH  0x0214
        ADDS  0x0215
        SUBH  0x0216
        SUBS  0x0217
        SACH  0x023E
        SACL  0x023F
        ZALH  0x0236
        ADDS  0x0237
        SUBH  0x0238
        SUBS  0x0239
        SUBH  0x0238
        SUBS  0x0239
        ADDH  0x023A
        ADDS  0x023B
        CALL  L840
        LDPK  4
        SACL  0x0240
        LT    0x0240
        MPY   0x024D
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0280
        LDPK  4
        ZALH  0x0238
        ADDS  0x0239
        SUBH  0x023A
        SUBS  0x023B
        SUBH  0x023A
        SUBS  0x023B
        ADDH  0x023C
        ADDS  0x023D
        CALL  L840
        LDPK  4
        SACL  0x0241
        LT    0x0241
        MPY   0x024D
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0281
        LDPK  4
        ZALH  0x023A
        ADDS  0x023B
        SUBH  0x023C
        SUBS  0x023D
        SUBH  0x023C
        SUBS  0x023D
        ADDH  0x023E
        ADDS  0x023F
        CALL  L840
        LDPK  4
        SACL  0x0242
        LT    0x0242
        MPY   0x024D
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0282
        CALL  L940
        ; --- stage 4
        SPM   0
        LDPK  5
        LT    0x0287
        LDPK  4
        MPY   0x024E
        PAC
        ADDH  0x0250
        SACH  0x0243
        LAC   0x0243,13
        SACH  0x0243
        LAC   0x0243
        ADDH  0x0236
        ADDS  0x0237
        SUBH  0x0238
        SUBS  0x0239
        SACH  0x0244
        SACL  0x0245
        LT    0x024F
        MPYU  0x0245
        PAC
        SACH  0x0243
        LAC   0x0243
        MPY   0x0244
        APAC
        SACH  0x022E
        SACL  0x022F
        ; --- stage 0
        SPM   0
        ZALH  0x0218
        ADDS  0x0219
        SUBH  0x021A
        SUBS  0x021B
        CALL  L880
        LDPK  4
        SACL  0x0240
        LT    0x0240
        MPY   0x0255
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0280
        LDPK  4
        ZALH  0x021A
        ADDS  0x021B
        SUBH  0x021C
        SUBS  0x021D
        CALL  L880
        LDPK  4
        SACL  0x0241
        LT    0x0241
        MPY   0x0255
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0281
        LDPK  4
        ZALH  0x021C
        ADDS  0x021D
        SUBH  0x021E
        SUBS  0x021F
        CALL  L880
        LDPK  4
        SACL  0x0242
        LT    0x0242
        MPY   0x0255
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0282
        CALL  L940
        ; --- stage 4
        SPM   0
        LDPK  5
        LT    0x0287
        LDPK  4
        MPY   0x0256
        PAC
        ADDH  0x0248
        SACH  0x0243
        LAC   0x0243,15
        SACH  0x0243
        LAC   0x0243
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
        SACH  0x0236
        SACL  0x0237
        ZALH  0x021A
        ADDS  0x021B
        SUBH  0x021C
        SUBS  0x021D
        SACH  0x0238
        SACL  0x0239
        ZALH  0x021C
        ADDS  0x021D
        SUBH  0x021E
        SUBS  0x021F
        SACH  0x023A
        SACL  0x023B
        ZALH  0x021E
        ADDS  0x021F
        SUBH  0x0220
        SUBS  0x0221
        SACH  0x023C
        SACL  0x023D
        ZALH  0x0236
        ADDS  0x0237
        SUBH  0x0238
        SUBS  0x0239
        CALL  L840
        LDPK  4
        SACL  0x0240
        LT    0x0240
        MPY   0x0257
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0280
        LDPK  4
        ZALH  0x0238
        ADDS  0x0239
        SUBH  0x023A
        SUBS  0x023B
        CALL  L840
        LDPK  4
        SACL  0x0241
        LT    0x0241
        MPY   0x0257
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0281
        LDPK  4
        ZALH  0x023A
        ADDS  0x023B
        SUBH  0x023C
        SUBS  0x023D
        CALL  L840
        LDPK  4
        SACL  0x0242
        LT    0x0242
        MPY   0x0257
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0282
        CALL  L940
        ; --- stage 4
        SPM   0
        LDPK  5
        LT    0x0287
        LDPK  4
        MPY   0x0258
        PAC
        ADDH  0x0250
        SACH  0x0243
        LAC   0x0243,13
        SACH  0x0243
        LAC   0x0243
        ADDH  0x0236
        ADDS  0x0237
        SACH  0x0244
        SACL  0x0245
        LT    0x024B
        MPYU  0x0245
        PAC
        SACH  0x0243
        LAC   0x0243
        MPY   0x0244
        APAC
        SACH  0x0232
        SACL  0x0233
        ; --- stage 0
        SPM   0
        ZALH  0x0218
        ADDS  0x0219
        SUBH  0x021A
        SUBS  0x021B
        SACH  0x0236
        SACL  0x0237
        ZALH  0x021A
        ADDS  0x021B
        SUBH  0x021C
        SUBS  0x021D
        SACH  0x0238
        SACL  0x0239
        ZALH  0x021C
        ADDS  0x021D
        SUBH  0x021E
        SUBS  0x021F
        SACH  0x023A
        SACL  0x023B
        ZALH  0x021E
        ADDS  0x021F
        SUBH  0x0220
        SUBS  0x0221
        SACH  0x023C
        SACL  0x023D
        ZALH  0x0220
        ADDS  0x0221
        SUBH  0x0222
        SUBS  0x0223
        SACH  0x023E
        SACL  0x023F
        ZALH  0x0236
        ADDS  0x0237
        SUBH  0x0238
        SUBS  0x0239
        SUBH  0x0238
        SUBS  0x0239
        ADDH  0x023A
        ADDS  0x023B
        CALL  L840
        LDPK  4
        SACL  0x0240
        LT    0x0240
        MPY   0x0257
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0280
        LDPK  4
        ZALH  0x0238
        ADDS  0x0239
        SUBH  0x023A
        SUBS  0x023B
        SUBH  0x023A
        SUBS  0x023B
        ADDH  0x023C
        ADDS  0x023D
        CALL  L840
        LDPK  4
        SACL  0x0241
        LT    0x0241
        MPY   0x0257
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0281
        LDPK  4
        ZALH  0x023A
        ADDS  0x023B
        SUBH  0x023C
        SUBS  0x023D
        SUBH  0x023C
        SUBS  0x023D
        ADDH  0x023E
        ADDS  0x023F
        CALL  L840
        LDPK  4
        SACL  0x0242
        LT    0x0242
        MPY   0x0257
        PAC
        ADD   0x0248,13
        CALL  L920
        LDPK  5
        SACL  0x0282
        CALL  L940
        ; --- stage 4
        SPM   0
        LDPK  5
        LT    0x0287
        LDPK  4
        MPY   0x0258
        PAC
        ADDH  0x0250
        SACH  0x0243
        LAC   0x0243,13
        SACH  0x0243
        LAC   0x0243
        ADDH  0x0236
        ADDS  0x0237
        SUBH  0x0238
        SUBS  0x0239
        SACH  0x0244
        SACL  0x0245
        LT    0x024F
        MPYU  0x0245
        PAC
        SACH  0x0243
        LAC   0x0243
        MPY   0x0244
        APAC
        SACH  0x0234
        SACL  0x0235
        IDLE
L840    BLZ   L847
        SUB   0x0248,12
        BGEZ  L853
        ADD   0x0248,12
        SACL  0x0243,3
        LAC   0x0243
        RET
L847    ADD   0x0248,12
        BLZ   L857
        SUB   0x0248,12
        SACL  0x0243,3
        LAC   0x0243
        RET
L853    ; (emulator: count a clamped input)
        LDPK  5
        LAC   0x0292
        RET
L857    ; (emulator: count a clamped input)
        LAC   0x0259
        RET
L860    BLZ   L867
        SUB   0x0248,13
        BGEZ  L873
        ADD   0x0248,13
        SACL  0x0243,2
        LAC   0x0243
        RET
L867    ADD   0x0248,13
        BLZ   L877
        SUB   0x0248,13
        SACL  0x0243,2
        LAC   0x0243
        RET
L873    ; (emulator: count a clamped input)
        LDPK  5
        LAC   0x0292
        RET
L877    ; (emulator: count a clamped input)
        LAC   0x0259
        RET
L880    BLZ   L887
        SUB   0x0248,14
        BGEZ  L893
        ADD   0x0248,14
        SACL  0x0243,1
        LAC   0x0243
        RET
L887    ADD   0x0248,14
        BLZ   L897
        SUB   0x0248,14
        SACL  0x0243,1
        LAC   0x0243
        RET
L893    ; (emulator: count a clamped input)
        LDPK  5
        LAC   0x0292
        RET
L897    ; (emulator: count a clamped input)
        LAC   0x0259
        RET
L900    BLZ   L907
        SUBH  0x024C
        BGEZ  L913
        ADDH  0x024C
        SFR
        SFR
        RET
L907    ADDH  0x024C
        BLZ   L917
        SUBH  0x024C
        SFR
        SFR
        RET
L913    ; (emulator: count a clamped input)
        LDPK  5
        LAC   0x0292
        RET
L917    ; (emulator: count a clamped input)
        LAC   0x0259
        RET
L920    BLZ   L927
        SUBH  0x025A
        BGEZ  L933
        ADDH  0x025A
        SACH  0x0243,2
        LAC   0x0243
        RET
L927    ADDH  0x025A
        BLZ   L937
        SUBH  0x025A
        SACH  0x0243,2
        LAC   0x0243
        RET
L933    ; (emulator: count a clamped input)
        LDPK  5
        LAC   0x0292
        RET
L937    ; (emulator: count a clamped input)
        LAC   0x0259
        RET
L940    ; --- stage 1
        SPM   0
        LAC   0x0288,14
        MPYK  0
        LAR   AR1,0x0298
        RPTK  2
        MAC   0x0122,*+
        APAC
        BLZ   L964
        RPTK  7
        SFR
        ADDH  0x0295
        SACH  0x028D
        SACL  0x028E
        LAR   AR1,0x028D
        LT    0x028E
        LAC   *-
        SUB   *
        SACL  0x028F
        ZALR  *
        MPYU  0x028F
        APAC
        SACH  0x0283
        B     L980
L964    NEG
        RPTK  7
        SFR
        ADDH  0x0295
        SACH  0x028D
        SACL  0x028E
        LAR   AR1,0x028D
        LT    0x028E
        LAC   *-
        SUB   *
        SACL  0x028F
        LAC   0x0292
        SUBH  *
        MPYU  0x028F
        SPAC
        SACH  0x0283
L980    LAC   0x0289,14
        MPYK  0
        LAR   AR1,0x0298
        RPTK  2
        MAC   0x0125,*+
        APAC
        BLZ   L1002
        RPTK  7
        SFR
        ADDH  0x0295
        SACH  0x028D
        SACL  0x028E
        LAR   AR1,0x028D
        LT    0x028E
        LAC   *-
        SUB   *
        SACL  0x028F
        ZALR  *
        MPYU  0x028F
        APAC
        SACH  0x0284
        B     L1018
L1002   NEG
        RPTK  7
        SFR
        ADDH  0x0295
        SACH  0x028D
        SACL  0x028E
        LAR   AR1,0x028D
        LT    0x028E
        LAC   *-
        SUB   *
        SACL  0x028F
        LAC   0x0292
        SUBH  *
        MPYU  0x028F
        SPAC
        SACH  0x0284
L1018   ; --- stage 2
        SPM   0
        LAC   0x028A,15
        MPYK  0
        LAR   AR1,0x0297
        RPTK  1
        MAC   0x0128,*+
        APAC
        BLZ   L1042
        RPTK  9
        SFR
        ADDH  0x0295
        SACH  0x028D
        SACL  0x028E
        LAR   AR1,0x028D
        LT    0x028E
        LAC   *-
        SUB   *
        SACL  0x028F
        ZALR  *
        MPYU  0x028F
        APAC
        SACH  0x0285
        B     L1058
L1042   NEG
        RPTK  9
        SFR
        ADDH  0x0295
        SACH  0x028D
        SACL  0x028E
        LAR   AR1,0x028D
        LT    0x028E
        LAC   *-
        SUB   *
        SACL  0x028F
        LAC   0x0292
        SUBH  *
        MPYU  0x028F
        SPAC
        SACH  0x0285
L1058   LAC   0x028B,15
        MPYK  0
        LAR   AR1,0x0297
        RPTK  1
        MAC   0x012A,*+
        APAC
        BLZ   L1080
        RPTK  9
        SFR
        ADDH  0x0295
        SACH  0x028D
        SACL  0x028E
        LAR   AR1,0x028D
        LT    0x028E
        LAC   *-
        SUB   *
        SACL  0x028F
        ZALR  *
        MPYU  0x028F
        APAC
        SACH  0x0286
        B     L1096
L1080   NEG
        RPTK  9
        SFR
        ADDH  0x0295
        SACH  0x028D
        SACL  0x028E
        LAR   AR1,0x028D
        LT    0x028E
        LAC   *-
        SUB   *
        SACL  0x028F
        LAC   0x0292
        SUBH  *
        MPYU  0x028F
        SPAC
        SACH  0x0286
L1096   ; --- stage 3
        SPM   0
        LAC   0x028C,15
        MPYK  0
        LAR   AR1,0x0296
        RPTK  1
        MAC   0x012C,*+
        APAC
        BLZ   L1120
        RPTK  8
        SFR
        ADDH  0x0295
        SACH  0x028D
        SACL  0x028E
        LAR   AR1,0x028D
        LT    0x028E
        LAC   *-
        SUB   *
        SACL  0x028F
        ZALR  *
        MPYU  0x028F
        APAC
        SACH  0x0287
        B     L1136
L1120   NEG
        RPTK  8
        SFR
        ADDH  0x0295
        SACH  0x028D
        SACL  0x028E
        LAR   AR1,0x028D
        LT    0x028E
        LAC   *-
        SUB   *
        SACL  0x028F
        LAC   0x0292
        SUBH  *
        MPYU  0x028F
        SPAC
        SACH  0x0287
L1136   RET
