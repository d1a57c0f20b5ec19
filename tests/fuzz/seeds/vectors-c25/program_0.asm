; anticipator DSP program: 1562 code words, 737 table words in program memory, 208 data words
        SOVM
        LARP  1
        ; --- stage 0
        SPM   0
        ZALH  0x0000
        ADDS  0x0001
        SUBH  0x0002
        SUBS  0x0003
        SACH  0x008B
        SACL  0x008C
        ZALH  0x0002
        ADDS  0x0003
        SUBH  0x0004
        SUBS  0x0005
        SACH  0x008D
        SACL  0x008E
        ZALH  0x0004
        ADDS  0x0005
        SUBH  0x0006
        SUBS  0x0007
        SACH  0x008F
        SACL  0x0090
        ZALH  0x008B
        ADDS  0x008C
        ADD   0x00B4,1
        CALL  L782
        SACH  0x0095
        LT    0x0095
        MPY   0x00B1
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0036
        ZALH  0x008D
        ADDS  0x008E
        ADD   0x00B4,1
        CALL  L782
        SACH  0x0096
        LT    0x0096
        MPY   0x00B1
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0037
        ZALH  0x008F
        ADDS  0x0090
        ADD   0x00B4,1
        CALL  L782
        SACH  0x0097
        LT    0x0097
        MPY   0x00B1
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0038
        CALL  L966
        ; --- stage 4
        SPM   0
        LT    0x0061
        MPY   0x00B2
        PAC
        ADD   0x00B4,13
        RPTK  13
        SFR
        ADDH  0x0000
        ADDS  0x0001
        SACH  0x0024
        SACL  0x0025
        ; --- stage 0
        SPM   0
        ZALH  0x0000
        ADDS  0x0001
        SUBH  0x0002
        SUBS  0x0003
        SACH  0x008B
        SACL  0x008C
        ZALH  0x0002
        ADDS  0x0003
        SUBH  0x0004
        SUBS  0x0005
        SACH  0x008D
        SACL  0x008E
        ZALH  0x0004
        ADDS  0x0005
        SUBH  0x0006
        SUBS  0x0007
        SACH  0x008F
        SACL  0x0090
        ZALH  0x0006
        ADDS  0x0007
        SUBH  0x0008
        SUBS  0x0009
        SACH  0x0091
        SACL  0x0092
        ZALH  0x008B
        ADDS  0x008C
        SUBH  0x008D
        SUBS  0x008E
        CALL  L766
        SACH  0x0095
        LT    0x0095
        MPY   0x00B5
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0036
        ZALH  0x008D
        ADDS  0x008E
        SUBH  0x008F
        SUBS  0x0090
        CALL  L766
        SACH  0x0096
        LT    0x0096
        MPY   0x00B5
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0037
        ZALH  0x008F
        ADDS  0x0090
        SUBH  0x0091
        SUBS  0x0092
        CALL  L766
        SACH  0x0097
        LT    0x0097
        MPY   0x00B5
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0038
        CALL  L966
        ; --- stage 4
        SPM   0
        LT    0x0061
        MPY   0x00B6
        PAC
        ADDH  0x00B8
        RPTK  17
        SFR
        ADDH  0x008B
        ADDS  0x008C
        SACH  0x00A2
        SACL  0x00A3
        LT    0x00B7
        MPYU  0x00A3
        PAC
        SACH  0x009F
        LAC   0x009F
        MPY   0x00A2
        APAC
        SACH  0x0026
        SACL  0x0027
        ; --- stage 0
        SPM   0
        ZALH  0x0000
        ADDS  0x0001
        SUBH  0x0002
        SUBS  0x0003
        SACH  0x008B
        SACL  0x008C
        ZALH  0x0002
        ADDS  0x0003
        SUBH  0x0004
        SUBS  0x0005
        SACH  0x008D
        SACL  0x008E
        ZALH  0x0004
        ADDS  0x0005
        SUBH  0x0006
        SUBS  0x0007
        SACH  0x008F
        SACL  0x0090
        ZALH  0x0006
        ADDS  0x0007
        SUBH  0x0008
        SUBS  0x0009
        SACH  0x0091
        SACL  0x0092
        ZALH  0x0008
        ADDS  0x0009
        SUBH  0x000A
        SUBS  0x000B
        SACH  0x0093
        SACL  0x0094
        ZALH  0x008B
        ADDS  0x008C
        SUBH  0x008D
        SUBS  0x008E
        SUBH  0x008D
        SUBS  0x008E
        ADDH  0x008F
        ADDS  0x0090
        CALL  L762
        SACH  0x0095
        LT    0x0095
        MPY   0x00B9
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0036
        ZALH  0x008D
        ADDS  0x008E
        SUBH  0x008F
        SUBS  0x0090
        SUBH  0x008F
        SUBS  0x0090
        ADDH  0x0091
        ADDS  0x0092
        CALL  L762
        SACH  0x0096
        LT    0x0096
        MPY   0x00B9
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0037
        ZALH  0x008F
        ADDS  0x0090
        SUBH  0x0091
        SUBS  0x0092
        SUBH  0x0091
        SUBS  0x0092
        ADDH  0x0093
        ADDS  0x0094
        CALL  L762
        SACH  0x0097
        LT    0x0097
        MPY   0x00B9
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0038
        CALL  L966
        ; --- stage 4
        SPM   0
        LT    0x0061
        MPY   0x00BA
        PAC
        ADDH  0x00BC
        RPTK  18
        SFR
        ADDH  0x008B
        ADDS  0x008C
        SUBH  0x008D
        SUBS  0x008E
        SACH  0x00A2
        SACL  0x00A3
        LT    0x00BB
        MPYU  0x00A3
        PAC
        SACH  0x009F
        LAC   0x009F
        MPY   0x00A2
        APAC
        SACH  0x0028
        SACL  0x0029
        ; --- stage 0
        SPM   0
        ZALH  0x000C
        ADDS  0x000D
        SUBH  0x000E
        SUBS  0x000F
        SACH  0x008B
        SACL  0x008C
        ZALH  0x000E
        ADDS  0x000F
        SUBH  0x0010
        SUBS  0x0011
        SACH  0x008D
        SACL  0x008E
        ZALH  0x0010
        ADDS  0x0011
        SUBH  0x0012
        SUBS  0x0013
        SACH  0x008F
        SACL  0x0090
        ZALH  0x008B
        ADDS  0x008C
        ADD   0x00B4,1
        CALL  L782
        SACH  0x0095
        LT    0x0095
        MPY   0x00BD
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0036
        ZALH  0x008D
        ADDS  0x008E
        ADD   0x00B4,1
        CALL  L782
        SACH  0x0096
        LT    0x0096
        MPY   0x00BD
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0037
        ZALH  0x008F
        ADDS  0x0090
        ADD   0x00B4,1
        CALL  L782
        SACH  0x0097
        LT    0x0097
        MPY   0x00BD
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0038
        CALL  L966
        ; --- stage 4
        SPM   0
        LT    0x0061
        MPY   0x00BE
        PAC
        ADD   0x00B4,13
        RPTK  13
        SFR
        ADDH  0x000C
        ADDS  0x000D
        SACH  0x002A
        SACL  0x002B
        ; --- stage 0
        SPM   0
        ZALH  0x000C
        ADDS  0x000D
        SUBH  0x000E
        SUBS  0x000F
        SACH  0x008B
        SACL  0x008C
        ZALH  0x000E
        ADDS  0x000F
        SUBH  0x0010
        SUBS  0x0011
        SACH  0x008D
        SACL  0x008E
        ZALH  0x0010
        ADDS  0x0011
        SUBH  0x0012
        SUBS  0x0013
        SACH  0x008F
        SACL  0x0090
        ZALH  0x0012
        ADDS  0x0013
        SUBH  0x0014
        SUBS  0x0015
        SACH  0x0091
        SACL  0x0092
        ZALH  0x008B
        ADDS  0x008C
        SUBH  0x008D
        SUBS  0x008E
        CALL  L766
        SACH  0x0095
        LT    0x0095
        MPY   0x00C0
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0036
        ZALH  0x008D
        ADDS  0x008E
        SUBH  0x008F
        SUBS  0x0090
        CALL  L766
        SACH  0x0096
        LT    0x0096
        MPY   0x00C0
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0037
        ZALH  0x008F
        ADDS  0x0090
        SUBH  0x0091
        SUBS  0x0092
        CALL  L766
        SACH  0x0097
        LT    0x0097
        MPY   0x00C0
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0038
        CALL  L966
        ; --- stage 4
        SPM   0
        LT    0x0061
        MPY   0x00C1
        PAC
        ADDH  0x00B8
        RPTK  17
        SFR
        ADDH  0x008B
        ADDS  0x008C
        SACH  0x00A2
        SACL  0x00A3
        LT    0x00C2
        MPYU  0x00A3
        PAC
        SACH  0x009F
        LAC   0x009F
        MPY   0x00A2
        APAC
        SACH  0x002C
        SACL  0x002D
        ; --- stage 0
        SPM   0
        ZALH  0x000C
        ADDS  0x000D
        SUBH  0x000E
        SUBS  0x000F
        SACH  0x008B
        SACL  0x008C
        ZALH  0x000E
        ADDS  0x000F
        SUBH  0x0010
        SUBS  0x0011
        SACH  0x008D
        SACL  0x008E
        ZALH  0x0010
        ADDS  0x0011
        SUBH  0x0012
        SUBS  0x0013
        SACH  0x008F
        SACL  0x0090
        ZALH  0x0012
        ADDS  0x0013
        SUBH  0x0014
        SUBS  0x0015
        SACH  0x0091
        SACL  0x0092
        ZALH  0x0014
        ADDS  0x0015
        SUBH  0x0016
        SUBS  0x0017
        SACH  0x0093
        SACL  0x0094
        ZALH  0x008B
        ADDS  0x008C
        SUBH  0x008D
        SUBS  0x008E
        SUBH  0x008D
        SUBS  0x008E
        ADDH  0x008F
        ADDS  0x0090
        CALL  L762
        SACH  0x0095
        LT    0x0095
        MPY   0x00C3
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0036
        ZALH  0x008D
        ADDS  0x008E
        SUBH  0x008F
        SUBS  0x0090
        SUBH  0x008F
        SUBS  0x0090
        ADDH  0x0091
        ADDS  0x0092
        CALL  L762
        SACH  0x0096
        LT    0x0096
        MPY   0x00C3
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0037
        ZALH  0x008F
        ADDS  0x0090
        SUBH  0x0091
        SUBS  0x0092
        SUBH  0x0091
        SUBS  0x0092
        ADDH  0x0093
        ADDS  0x0094
        CALL  L762
        SACH  0x0097
        LT    0x0097
        MPY   0x00C3
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0038
        CALL  L966
        ; --- stage 4
        SPM   0
        LT    0x0061
        MPY   0x00C4
        PAC
        ADDH  0x00BC
        RPTK  18
        SFR
        ADDH  0x008B
        ADDS  0x008C
        SUBH  0x008D
        SUBS  0x008E
        SACH  0x00A2
        SACL  0x00A3
        LT    0x00C5
        MPYU  0x00A3
        PAC
        SACH  0x009F
        LAC   0x009F
        MPY   0x00A2
        APAC
        SACH  0x002E
        SACL  0x002F
        ; --- stage 0
        SPM   0
        ZALH  0x0018
        ADDS  0x0019
        SUBH  0x001A
        SUBS  0x001B
        SACH  0x008B
        SACL  0x008C
        ZALH  0x001A
        ADDS  0x001B
        SUBH  0x001C
        SUBS  0x001D
        SACH  0x008D
        SACL  0x008E
        ZALH  0x001C
        ADDS  0x001D
        SUBH  0x001E
        SUBS  0x001F
        SACH  0x008F
        SACL  0x0090
        ZALH  0x008B
        ADDS  0x008C
        CALL  L770
        SACH  0x0095
        LT    0x0095
        MPY   0x00C6
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0036
        ZALH  0x008D
        ADDS  0x008E
        CALL  L770
        SACH  0x0096
        LT    0x0096
        MPY   0x00C6
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0037
        ZALH  0x008F
        ADDS  0x0090
        CALL  L770
        SACH  0x0097
        LT    0x0097
        MPY   0x00C6
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0038
        CALL  L966
        ; --- stage 4
        SPM   0
        LT    0x0061
        MPY   0x00C7
        PAC
        ADDH  0x00B4
        RPTK  16
        SFR
        ADDH  0x0018
        ADDS  0x0019
        SACH  0x0030
        SACL  0x0031
        ; --- stage 0
        SPM   0
        ZALH  0x0018
        ADDS  0x0019
        SUBH  0x001A
        SUBS  0x001B
        SACH  0x008B
        SACL  0x008C
        ZALH  0x001A
        ADDS  0x001B
        SUBH  0x001C
        SUBS  0x001D
        SACH  0x008D
        SACL  0x008E
        ZALH  0x001C
        ADDS  0x001D
        SUBH  0x001E
        SUBS  0x001F
        SACH  0x008F
        SACL  0x0090
        ZALH  0x001E
        ADDS  0x001F
        SUBH  0x0020
        SUBS  0x0021
        SACH  0x0091
        SACL  0x0092
        ZALH  0x008B
        ADDS  0x008C
        SUBH  0x008D
        SUBS  0x008E
        CALL  L762
        SACH  0x0095
        LT    0x0095
        MPY   0x00C9
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0036
        ZALH  0x008D
        ADDS  0x008E
        SUBH  0x008F
        SUBS  0x0090
        CALL  L762
        SACH  0x0096
        LT    0x0096
        MPY   0x00C9
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0037
        ZALH  0x008F
        ADDS  0x0090
        SUBH  0x0091
        SUBS  0x0092
        CALL  L762
        SACH  0x0097
        LT    0x0097
        MPY   0x00C9
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0038
        CALL  L966
        ; --- stage 4
        SPM   0
        LT    0x0061
        MPY   0x00CA
        PAC
        ADDH  0x00BC
        RPTK  18
        SFR
        ADDH  0x008B
        ADDS  0x008C
        SACH  0x00A2
        SACL  0x00A3
        LT    0x00CB
        MPYU  0x00A3
        PAC
        SACH  0x009F
        LAC   0x009F
        MPY   0x00A2
        APAC
        SACH  0x0032
        SACL  0x0033
        ; --- stage 0
        SPM   0
        ZALH  0x0018
        ADDS  0x0019
        SUBH  0x001A
        SUBS  0x001B
        SACH  0x008B
        SACL  0x008C
        ZALH  0x001A
        ADDS  0x001B
        SUBH  0x001C
        SUBS  0x001D
        SACH  0x008D
        SACL  0x008E
        ZALH  0x001C
        ADDS  0x001D
        SUBH  0x001E
        SUBS  0x001F
        SACH  0x008F
        SACL  0x0090
        ZALH  0x001E
        ADDS  0x001F
        SUBH  0x0020
        SUBS  0x0021
        SACH  0x0091
        SACL  0x0092
        ZALH  0x0020
        ADDS  0x0021
        SUBH  0x0022
        SUBS  0x0023
        SACH  0x0093
        SACL  0x0094
        ZALH  0x008B
        ADDS  0x008C
        SUBH  0x008D
        SUBS  0x008E
        SUBH  0x008D
        SUBS  0x008E
        ADDH  0x008F
        ADDS  0x0090
        CALL  L762
        SACH  0x0095
        LT    0x0095
        MPY   0x00CC
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0036
        ZALH  0x008D
        ADDS  0x008E
        SUBH  0x008F
        SUBS  0x0090
        SUBH  0x008F
        SUBS  0x0090
        ADDH  0x0091
        ADDS  0x0092
        CALL  L762
        SACH  0x0096
        LT    0x0096
        MPY   0x00CC
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0037
        ZALH  0x008F
        ADDS  0x0090
        SUBH  0x0091
        SUBS  0x0092
        SUBH  0x0091
        SUBS  0x0092
        ADDH  0x0093
        ADDS  0x0094
        CALL  L762
        SACH  0x0097
        LT    0x0097
        MPY   0x00CC
        PAC
        ADD   0x00B4,13
        CALL  L830
        SACH  0x0038
        CALL  L966
        ; --- stage 4
        SPM   0
        LT    0x0061
        MPY   0x00CD
        PAC
        ADDH  0x00BC
        RPTK  18
        SFR
        ADDH  0x008B
        ADDS  0x008C
        SUBH  0x008D
        SUBS  0x008E
        SACH  0x00A2
        SACL  0x00A3
        LT    0x00CE
        MPYU  0x00A3
        PAC
        SACH  0x009F
        LAC   0x009F
        MPY   0x00A2
        APAC
        SACH  0x0034
        SACL  0x0035
        IDLE
L762    SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
L766    SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
L770    SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
        SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
        SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
L782    SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
        SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
        SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
        SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
        SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
        SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
        SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
        SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
        SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
        SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
        SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
        SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
L830    SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
        SACH  0x00AC
        SACL  0x00AD
        ADDH  0x00AC
        ADDS  0x00AD
        RET
L839    SACH  0x009A
        ABS
        SACH  0x0098
        SACL  0x0099
        BLZ   L868
        RPTK  8
        SFR
        SACH  0x00A4,1
        SACL  0x009D
        LAC   0x00A4
        ADD   0x00AF
        TBLR  0x009B
        ADDK  1
        TBLR  0x009C
        LAC   0x009D
        ANDK  0x7FFF
        SACL  0x009D
        LAC   0x009C
        SUB   0x009B
        SACL  0x009E
        SPM   0
        LT    0x009D
        MPY   0x009E
        PAC
        ADD   0x00B4,14
        SACH  0x009F,1
        LAC   0x009F
        ADD   0x009B
        B     L869
L868    LAC   0x00B0
L869    SACL  0x00A0
        LAC   0x009A
        BGEZ  L875
        LAC   0x00A0
        NEG
        B     L876
L875    LAC   0x00A0
L876    SACL  0x00A1
        RET
L878    SACH  0x009A
        ABS
        SACH  0x0098
        SACL  0x0099
        BLZ   L912
        SUBH  0x00CF
        SUBS  0x00AF
        BGEZ  L912
        ZALH  0x0098
        ADDS  0x0099
        RPTK  3
        SFR
        SACH  0x00A4,1
        SACL  0x009D
        LAC   0x00A4
        ADD   0x00AF
        TBLR  0x009B
        ADDK  1
        TBLR  0x009C
        LAC   0x009D
        ANDK  0x7FFF
        SACL  0x009D
        LAC   0x009C
        SUB   0x009B
        SACL  0x009E
        SPM   0
        LT    0x009D
        MPY   0x009E
        PAC
        ADD   0x00B4,14
        SACH  0x009F,1
        LAC   0x009F
        ADD   0x009B
        B     L913
L912    LAC   0x00B0
L913    SACL  0x00A0
        LAC   0x009A
        BGEZ  L919
        LAC   0x00A0
        NEG
        B     L920
L919    LAC   0x00A0
L920    SACL  0x00A1
        RET
L922    SACH  0x009A
        ABS
        SACH  0x0098
        SACL  0x0099
        BLZ   L956
        SUBH  0x00CF
        SUBS  0x00AF
        BGEZ  L956
        ZALH  0x0098
        ADDS  0x0099
        RPTK  3
        SFR
        SACH  0x00A4,1
        SACL  0x009D
        LAC   0x00A4
        ADD   0x00AF
        TBLR  0x009B
        ADDK  1
        TBLR  0x009C
        LAC   0x009D
        ANDK  0x7FFF
        SACL  0x009D
        LAC   0x009C
        SUB   0x009B
        SACL  0x009E
        SPM   0
        LT    0x009D
        MPY   0x009E
        PAC
        ADD   0x00B4,14
        SACH  0x009F,1
        LAC   0x009F
        ADD   0x009B
        B     L957
L956    LAC   0x00B0
L957    SACL  0x00A0
        LAC   0x009A
        BGEZ  L963
        LAC   0x00A0
        NEG
        B     L964
L963    LAC   0x00A0
L964    SACL  0x00A1
        RET
L966    ; --- stage 1
        SPM   0
        LAC   0x0062,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x0101,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x0039
        SPM   0
        LAC   0x0063,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x0104,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x003A
        SPM   0
        LAC   0x0064,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x0107,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x003B
        SPM   0
        LAC   0x0065,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x010A,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x003C
        SPM   0
        LAC   0x0066,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x010D,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x003D
        SPM   0
        LAC   0x0067,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x0110,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x003E
        SPM   0
        LAC   0x0068,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x0113,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x003F
        SPM   0
        LAC   0x0069,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x0116,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x0040
        SPM   0
        LAC   0x006A,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x0119,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x0041
        SPM   0
        LAC   0x006B,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x011C,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x0042
        SPM   0
        LAC   0x006C,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x011F,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x0043
        SPM   0
        LAC   0x006D,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x0122,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x0044
        SPM   0
        LAC   0x006E,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x0125,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x0045
        SPM   0
        LAC   0x006F,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x0128,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x0046
        SPM   0
        LAC   0x0070,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x012B,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x0047
        SPM   0
        LAC   0x0071,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x012E,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x0048
        SPM   0
        LAC   0x0072,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x0131,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x0049
        SPM   0
        LAC   0x0073,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x0134,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x004A
        SPM   0
        LAC   0x0074,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x0137,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x004B
        SPM   0
        LAC   0x0075,14
        MPYK  0
        LRLK  AR1,0x0036
        RPTK  2
        MAC   0x013A,*+
        APAC
        CALL  L839
        LAC   0x00A1
        SACL  0x004C
        ; --- stage 2
        SPM   3
        LAC   0x0076,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x013D,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x004D
        SPM   3
        LAC   0x0077,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x0151,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x004E
        SPM   3
        LAC   0x0078,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x0165,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x004F
        SPM   3
        LAC   0x0079,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x0179,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x0050
        SPM   3
        LAC   0x007A,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x018D,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x0051
        SPM   3
        LAC   0x007B,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x01A1,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x0052
        SPM   3
        LAC   0x007C,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x01B5,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x0053
        SPM   3
        LAC   0x007D,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x01C9,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x0054
        SPM   3
        LAC   0x007E,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x01DD,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x0055
        SPM   3
        LAC   0x007F,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x01F1,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x0056
        SPM   3
        LAC   0x0080,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x0205,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x0057
        SPM   3
        LAC   0x0081,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x0219,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x0058
        SPM   3
        LAC   0x0082,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x022D,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x0059
        SPM   3
        LAC   0x0083,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x0241,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x005A
        SPM   3
        LAC   0x0084,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x0255,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x005B
        SPM   3
        LAC   0x0085,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x0269,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x005C
        SPM   3
        LAC   0x0086,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x027D,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x005D
        SPM   3
        LAC   0x0087,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x0291,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x005E
        SPM   3
        LAC   0x0088,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x02A5,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x005F
        SPM   3
        LAC   0x0089,9
        MPYK  0
        LRLK  AR1,0x0039
        RPTK  19
        MAC   0x02B9,*+
        APAC
        CALL  L878
        LAC   0x00A1
        SACL  0x0060
        ; --- stage 3
        SPM   3
        LAC   0x008A,9
        MPYK  0
        LRLK  AR1,0x004D
        RPTK  19
        MAC   0x02CD,*+
        APAC
        CALL  L922
        LAC   0x00A1
        SACL  0x0061
        RET
