name: field_40_trial25
dimension: 2
bounds:
  low:
  - 0.0
  - 0.0
  high:
  - 40.0
  - 40.0
robot_radius: 0.25
start:
  position:
  - 1.5
  - 1.5
  heading_deg: 45.0
goal:
- 38.5
- 38.5
obstacles:
- id: field-0
  type: circle
  center:
  - 4.852442036441307
  - 3.885770429363652
  radius: 0.932977118708364
- id: field-1
  type: circle
  center:
  - 1.3375941769785182
  - 25.977263290675417
  radius: 0.7116672676983069
- id: field-2
  type: circle
  center:
  - 32.368294884929334
  - 37.089801487402966
  radius: 0.8568999712555507
- id: field-3
  type: circle
  center:
  - 36.4235584491669
  - 16.77789783272831
  radius: 0.3052930036103383
- id: field-4
  type: circle
  center:
  - 2.714121744985226
  - 15.755597495138908
  radius: 0.8820636206452719
- id: field-5
  type: circle
  center:
  - 26.800726523276925
  - 2.770051964684697
  radius: 0.8722378388324314
- id: field-6
  type: circle
  center:
  - 7.34981951765643
  - 11.019822337635523
  radius: 0.4635557282162443
- id: field-7
  type: circle
  center:
  - 20.94533029876825
  - 38.34680847077814
  radius: 0.5754528742889227
- id: field-8
  type: circle
  center:
  - 18.897959412505184
  - 14.735151902973087
  radius: 0.9843824723268682
- id: field-9
  type: circle
  center:
  - 12.772688192503486
  - 16.796843008386354
  radius: 0.3340221427317165
- id: field-10
  type: circle
  center:
  - 16.845113608395422
  - 31.003826547456484
  radius: 0.8251402006669746
- id: field-11
  type: circle
  center:
  - 6.585639219081414
  - 1.8804672712626265
  radius: 0.38080684050180724
- id: field-12
  type: circle
  center:
  - 22.93535865122155
  - 21.58991318505369
  radius: 0.6111828857076349
- id: field-13
  type: circle
  center:
  - 4.958731542165602
  - 29.14172552536615
  radius: 0.7632226076085924
- id: field-14
  type: circle
  center:
  - 5.867591039195494
  - 14.085861521117366
  radius: 0.34963427299620364
- id: field-15
  type: circle
  center:
  - 19.351494092802856
  - 36.10736669299878
  radius: 0.4712392355484615
- id: field-16
  type: circle
  center:
  - 20.950728450253873
  - 7.984061112287858
  radius: 0.654835409514444
- id: field-17
  type: circle
  center:
  - 31.242752084549434
  - 9.797441274675196
  radius: 0.7286380630384433
- id: field-18
  type: circle
  center:
  - 7.791515983543744
  - 3.199744057270543
  radius: 0.4052494821270723
- id: field-19
  type: circle
  center:
  - 23.590508381327176
  - 16.413287163990024
  radius: 0.8801427289050683
- id: field-20
  type: circle
  center:
  - 2.371607491147778
  - 3.2358205056163607
  radius: 0.5141132240957897
- id: field-21
  type: circle
  center:
  - 35.2132176468522
  - 34.94225213994254
  radius: 0.8303403887370011
- id: field-22
  type: circle
  center:
  - 4.062957728463706
  - 6.641798585390996
  radius: 0.791373397263859
- id: field-23
  type: circle
  center:
  - 16.17342870082642
  - 4.953610432685199
  radius: 0.6568284284670731
- id: field-24
  type: circle
  center:
  - 28.26689881457176
  - 25.453137087177783
  radius: 0.5823736637663726
- id: field-25
  type: circle
  center:
  - 28.498307085774364
  - 21.112778158488222
  radius: 0.9526193056683865
- id: field-26
  type: circle
  center:
  - 26.9421783664263
  - 16.041841082417594
  radius: 0.9667911176044461
- id: field-27
  type: circle
  center:
  - 11.84397541698129
  - 8.3829143151453
  radius: 0.974562472216977
- id: field-28
  type: circle
  center:
  - 17.110419323263315
  - 23.312814428273803
  radius: 0.8859236422736345
- id: field-29
  type: circle
  center:
  - 10.243572747073783
  - 3.6317352031465457
  radius: 0.38190682882798144
- id: field-30
  type: circle
  center:
  - 33.42976683111081
  - 10.70012422084407
  radius: 0.8286630747038994
- id: field-31
  type: circle
  center:
  - 25.812638869662226
  - 32.79811523428583
  radius: 0.5527782232252861
- id: field-32
  type: circle
  center:
  - 2.4619768477957265
  - 21.422760301650833
  radius: 0.8831703626856853
- id: field-33
  type: circle
  center:
  - 26.53689433576148
  - 26.676420102581794
  radius: 0.9135818184154298
- id: field-34
  type: circle
  center:
  - 30.661504765242007
  - 2.636267961149734
  radius: 0.6319840498191668
- id: field-35
  type: circle
  center:
  - 33.87602266826222
  - 32.24133057127811
  radius: 0.40224690333953034
- id: field-36
  type: circle
  center:
  - 23.19098011097542
  - 19.320785947265673
  radius: 0.8454385325432858
- id: field-37
  type: circle
  center:
  - 1.331624794946717
  - 10.553235166083779
  radius: 0.34487880518528996
- id: field-38
  type: circle
  center:
  - 9.21622233362045
  - 11.062572534638232
  radius: 0.5430596619907662
- id: field-39
  type: circle
  center:
  - 13.692513460218695
  - 12.291970874043917
  radius: 0.5901114657374136
- id: field-40
  type: circle
  center:
  - 10.755626018643346
  - 38.66009477606678
  radius: 0.7274151416699404
- id: field-41
  type: circle
  center:
  - 38.367953943960295
  - 7.449433597580741
  radius: 0.6876075494521103
- id: field-42
  type: circle
  center:
  - 9.01952706338647
  - 7.484550168235884
  radius: 0.9911101079144484
- id: field-43
  type: circle
  center:
  - 13.757819923115598
  - 36.040017235746454
  radius: 0.6941855233056249
- id: field-44
  type: circle
  center:
  - 1.4292467038032686
  - 23.23817569220031
  radius: 0.3225540965757012
- id: field-45
  type: circle
  center:
  - 1.4907566818989237
  - 7.702993803512818
  radius: 0.8547174778276494
- id: field-46
  type: circle
  center:
  - 27.624946938358306
  - 12.752691756025417
  radius: 0.8962074436786369
- id: field-47
  type: circle
  center:
  - 31.661867630666233
  - 4.928047556928867
  radius: 0.7357684847953108
- id: field-48
  type: circle
  center:
  - 18.15780080926905
  - 32.96148731547108
  radius: 0.3135677039110236
- id: field-49
  type: circle
  center:
  - 29.98963087293565
  - 19.246298871921223
  radius: 0.7391177829156454
- id: field-50
  type: circle
  center:
  - 20.86480966863232
  - 2.543316021218169
  radius: 0.6652292137738696
- id: field-51
  type: circle
  center:
  - 4.350850762567032
  - 19.62602550865299
  radius: 0.826715450660525
- id: field-52
  type: circle
  center:
  - 12.774244583224348
  - 24.286987040820396
  radius: 0.869525234221822
- id: field-53
  type: circle
  center:
  - 30.727497003022144
  - 35.23847690433122
  radius: 0.47161710424909864
- id: field-54
  type: circle
  center:
  - 4.34456203472485
  - 35.646234337910016
  radius: 0.47410510450829957
- id: field-55
  type: circle
  center:
  - 18.221910629193836
  - 11.954135073428203
  radius: 0.35852433834098485
- id: field-56
  type: circle
  center:
  - 15.61209351108398
  - 1.0562340338057714
  radius: 0.32065144211763785
- id: field-57
  type: circle
  center:
  - 23.790980793797882
  - 35.722020914319245
  radius: 0.3053470192152431
- id: field-58
  type: circle
  center:
  - 38.766042376383375
  - 22.911325338421
  radius: 0.5283103046245627
- id: field-59
  type: circle
  center:
  - 23.155685180380623
  - 1.5343625308955837
  radius: 0.8119026753308991
- id: field-60
  type: circle
  center:
  - 38.21614644829662
  - 27.697014429600983
  radius: 0.6087541723798082
- id: field-61
  type: circle
  center:
  - 8.95959837242255
  - 13.593256876476362
  radius: 0.647964448079929
- id: field-62
  type: circle
  center:
  - 13.109186132782344
  - 26.856860028213305
  radius: 0.806164637617568
- id: field-63
  type: circle
  center:
  - 20.60109803444069
  - 12.9694601092037
  radius: 0.3575342988098956
- id: field-64
  type: circle
  center:
  - 21.236167353755306
  - 29.453315187640598
  radius: 0.6440599636823251
- id: field-65
  type: circle
  center:
  - 10.915900286381792
  - 17.795334158554503
  radius: 0.8090061226884733
- id: field-66
  type: circle
  center:
  - 24.94922250135171
  - 9.312638367362858
  radius: 0.931065774263528
- id: field-67
  type: circle
  center:
  - 17.931382170824918
  - 27.20626498016608
  radius: 0.9912534800532884
- id: field-68
  type: circle
  center:
  - 10.444384252307199
  - 19.98868756979664
  radius: 0.6085811029074967
- id: field-69
  type: circle
  center:
  - 28.19510358616205
  - 5.759741384894996
  radius: 0.9719513674221505
- id: field-70
  type: circle
  center:
  - 16.329883341127534
  - 34.705192558644804
  radius: 0.6613250046106519
- id: field-71
  type: circle
  center:
  - 12.42179912937041
  - 5.269247717341036
  radius: 0.7698827827098558
- id: field-72
  type: circle
  center:
  - 19.924533202526874
  - 20.962608481250147
  radius: 0.9329452263346352
- id: field-73
  type: circle
  center:
  - 20.043155532384954
  - 33.558310337210955
  radius: 0.5500679794925578
- id: field-74
  type: circle
  center:
  - 5.462719955482603
  - 8.929783234378927
  radius: 0.3245079401739498
- id: field-75
  type: circle
  center:
  - 30.645429959239483
  - 15.078304318711238
  radius: 0.7034858338320573
- id: field-76
  type: circle
  center:
  - 34.208661594903226
  - 4.200706018606883
  radius: 0.896749188962076
- id: field-77
  type: circle
  center:
  - 36.68758388902465
  - 8.66778062561233
  radius: 0.48764851046504737
- id: field-78
  type: circle
  center:
  - 25.7270956923974
  - 24.757574094798738
  radius: 0.5297258371062831
- id: field-79
  type: circle
  center:
  - 2.3357851974349444
  - 32.34939572392153
  radius: 0.9846895734600933
