name: field_40_trial43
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
  - 19.634212268378306
  - 26.432355780727967
  radius: 0.7041720404361331
- id: field-1
  type: circle
  center:
  - 29.715544876659727
  - 16.246559489747295
  radius: 0.5707037137829405
- id: field-2
  type: circle
  center:
  - 26.677743584666704
  - 28.458983484851014
  radius: 0.9459813377432331
- id: field-3
  type: circle
  center:
  - 26.023700628554014
  - 15.881414748528723
  radius: 0.38816344126568236
- id: field-4
  type: circle
  center:
  - 15.442648110160658
  - 33.09000603324654
  radius: 0.7159551184194435
- id: field-5
  type: circle
  center:
  - 13.1780980605481
  - 32.73491603613702
  radius: 0.3339431952694039
- id: field-6
  type: circle
  center:
  - 9.390574682609717
  - 30.89417505712402
  radius: 0.5735664546367579
- id: field-7
  type: circle
  center:
  - 9.428910612023461
  - 8.499090051770894
  radius: 0.521213875881716
- id: field-8
  type: circle
  center:
  - 20.740094020456045
  - 37.35708626240488
  radius: 0.8380101055677807
- id: field-9
  type: circle
  center:
  - 23.310804468728524
  - 24.91405931560156
  radius: 0.45985475995328606
- id: field-10
  type: circle
  center:
  - 22.528321316247116
  - 28.017753982111945
  radius: 0.9145564684408312
- id: field-11
  type: circle
  center:
  - 15.45920276828766
  - 27.906394650199147
  radius: 0.8501858100749657
- id: field-12
  type: circle
  center:
  - 22.591700994220385
  - 17.33860456167773
  radius: 0.755104667641888
- id: field-13
  type: circle
  center:
  - 31.39474484181538
  - 26.9267414267668
  radius: 0.4388131867370382
- id: field-14
  type: circle
  center:
  - 6.134101061203156
  - 16.49894698709033
  radius: 0.7970028336400876
- id: field-15
  type: circle
  center:
  - 26.25339167046216
  - 22.05255214210272
  radius: 0.9944162465743713
- id: field-16
  type: circle
  center:
  - 5.41205418852245
  - 23.37791365626797
  radius: 0.3964050136887421
- id: field-17
  type: circle
  center:
  - 6.127302253511727
  - 27.204514973185784
  radius: 0.4477027622017211
- id: field-18
  type: circle
  center:
  - 16.462086308488658
  - 2.0858814433824624
  radius: 0.739027305858038
- id: field-19
  type: circle
  center:
  - 16.514575255767067
  - 18.462816858985818
  radius: 0.527482911144818
- id: field-20
  type: circle
  center:
  - 13.233272610086537
  - 18.12059102600946
  radius: 0.8130255945315994
- id: field-21
  type: circle
  center:
  - 19.73631932396205
  - 14.198220332379003
  radius: 0.9415178669477926
- id: field-22
  type: circle
  center:
  - 33.899730108062705
  - 17.519869216758046
  radius: 0.5530022444998784
- id: field-23
  type: circle
  center:
  - 13.999760890517294
  - 6.158130780528673
  radius: 0.8145412241791807
- id: field-24
  type: circle
  center:
  - 10.271560407572967
  - 34.84056690981229
  radius: 0.9974333576093319
- id: field-25
  type: circle
  center:
  - 10.706695749981844
  - 11.434019955620972
  radius: 0.6353517068773833
- id: field-26
  type: circle
  center:
  - 11.742996297603185
  - 24.06804400646072
  radius: 0.9652247760552632
- id: field-27
  type: circle
  center:
  - 9.082169554195131
  - 1.3214485042345638
  radius: 0.6575408645247623
- id: field-28
  type: circle
  center:
  - 29.52627511489148
  - 38.62395291318632
  radius: 0.5464134899477971
- id: field-29
  type: circle
  center:
  - 27.9484113841356
  - 14.681524382630966
  radius: 0.3334548076920506
- id: field-30
  type: circle
  center:
  - 4.094896030871385
  - 12.986656224266909
  radius: 0.9247889972070624
- id: field-31
  type: circle
  center:
  - 34.96050350501118
  - 9.338787062372598
  radius: 0.7096312092537354
- id: field-32
  type: circle
  center:
  - 29.420916180155153
  - 25.082661157733227
  radius: 0.6339576736396564
- id: field-33
  type: circle
  center:
  - 24.87487053793899
  - 8.665376299908507
  radius: 0.5054404202610951
- id: field-34
  type: circle
  center:
  - 35.14468075449166
  - 23.918064645811604
  radius: 0.8859624748038724
- id: field-35
  type: circle
  center:
  - 3.6595048586757093
  - 20.438842748388478
  radius: 0.3160649151990621
- id: field-36
  type: circle
  center:
  - 13.698884932382871
  - 34.973328295299964
  radius: 0.7331476756789804
- id: field-37
  type: circle
  center:
  - 18.341062090726826
  - 19.27128433561481
  radius: 0.6508048270181236
- id: field-38
  type: circle
  center:
  - 14.236023128913018
  - 2.374756188714917
  radius: 0.7268725742276112
- id: field-39
  type: circle
  center:
  - 31.617842393780908
  - 36.39475029124854
  radius: 0.5617258129088125
- id: field-40
  type: circle
  center:
  - 26.818512249241042
  - 5.714800268629512
  radius: 0.8636005059962577
- id: field-41
  type: circle
  center:
  - 25.535834724294915
  - 18.413257463039038
  radius: 0.5533883036959852
- id: field-42
  type: circle
  center:
  - 29.438739597060266
  - 4.639786065522045
  radius: 0.4687441291745448
- id: field-43
  type: circle
  center:
  - 16.61934366364323
  - 9.910015198471411
  radius: 0.7970460226419286
- id: field-44
  type: circle
  center:
  - 18.450535597277185
  - 23.303112487913786
  radius: 0.9287590730138506
- id: field-45
  type: circle
  center:
  - 27.13983748418668
  - 34.18817364954725
  radius: 0.891473936714775
- id: field-46
  type: circle
  center:
  - 12.974361572610238
  - 29.544243456772776
  radius: 0.517939625433249
- id: field-47
  type: circle
  center:
  - 22.138740231116174
  - 15.26346612315686
  radius: 0.46805249281879197
- id: field-48
  type: circle
  center:
  - 7.17776184896365
  - 1.4918219214477855
  radius: 0.6363009303691278
- id: field-49
  type: circle
  center:
  - 2.3651141340429485
  - 11.347499501804567
  radius: 0.5821941003775111
- id: field-50
  type: circle
  center:
  - 37.74398053877382
  - 21.910943336035647
  radius: 0.8970921102963667
- id: field-51
  type: circle
  center:
  - 2.1366698660241052
  - 15.378262708457598
  radius: 0.8158087949707233
- id: field-52
  type: circle
  center:
  - 25.729921799717083
  - 35.81156438308942
  radius: 0.4283008513433514
- id: field-53
  type: circle
  center:
  - 36.50075724817327
  - 28.18837750237588
  radius: 0.9718583754229906
- id: field-54
  type: circle
  center:
  - 29.689005875037328
  - 12.918556727613355
  radius: 0.6007879463312726
- id: field-55
  type: circle
  center:
  - 21.856900458602475
  - 22.93549260959536
  radius: 0.707930544608965
- id: field-56
  type: circle
  center:
  - 23.591576625914627
  - 11.545303571461215
  radius: 0.9524299220008221
- id: field-57
  type: circle
  center:
  - 19.692403276359034
  - 10.630283588030053
  radius: 0.9613212987426474
- id: field-58
  type: circle
  center:
  - 32.182297063659064
  - 31.674722718652106
  radius: 0.4528510696969398
- id: field-59
  type: circle
  center:
  - 17.669628698734034
  - 28.923823682766916
  radius: 0.9318740705672972
- id: field-60
  type: circle
  center:
  - 17.19253583296089
  - 16.474162968231763
  radius: 0.9690855375716318
- id: field-61
  type: circle
  center:
  - 20.50240714616889
  - 1.3726844120828143
  radius: 0.6569903004978274
- id: field-62
  type: circle
  center:
  - 1.3098795088557837
  - 38.93867571855525
  radius: 0.4117538814380099
- id: field-63
  type: circle
  center:
  - 7.21175575984911
  - 12.293625888360475
  radius: 0.6046762082249864
- id: field-64
  type: circle
  center:
  - 30.982657713182356
  - 23.693343595361
  radius: 0.852978004476084
- id: field-65
  type: circle
  center:
  - 36.85058059158226
  - 32.82575934868785
  radius: 0.6681831224226348
- id: field-66
  type: circle
  center:
  - 8.372640338161977
  - 38.98495040879344
  radius: 0.41447347855970423
- id: field-67
  type: circle
  center:
  - 11.536226329253944
  - 27.538388676123315
  radius: 0.5411800107395948
- id: field-68
  type: circle
  center:
  - 36.13617326854832
  - 36.220129545706335
  radius: 0.5156470144869616
- id: field-69
  type: circle
  center:
  - 11.360475513499322
  - 37.741600060001936
  radius: 0.9343394030300436
- id: field-70
  type: circle
  center:
  - 19.316034185353576
  - 33.56645339870883
  radius: 0.5031017699920285
- id: field-71
  type: circle
  center:
  - 34.46459914757599
  - 3.2388807953755654
  radius: 0.7681242640611438
- id: field-72
  type: circle
  center:
  - 2.9583324765701264
  - 32.598453304041946
  radius: 0.6439976012549304
- id: field-73
  type: circle
  center:
  - 4.386310086097112
  - 4.753488316150619
  radius: 0.5033258197257013
- id: field-74
  type: circle
  center:
  - 12.441299215667623
  - 8.666326564049887
  radius: 0.8999954682408333
- id: field-75
  type: circle
  center:
  - 10.628903907792271
  - 19.807101114492777
  radius: 0.8223979761461235
- id: field-76
  type: circle
  center:
  - 16.22454820982903
  - 37.313176591229315
  radius: 0.3291180211441325
- id: field-77
  type: circle
  center:
  - 21.97837537584418
  - 20.144685280736034
  radius: 0.4647215945833376
- id: field-78
  type: circle
  center:
  - 26.14507056421884
  - 31.291574367911583
  radius: 0.990178916190827
- id: field-79
  type: circle
  center:
  - 20.321267916217526
  - 29.03435946953812
  radius: 0.7853454954555537
