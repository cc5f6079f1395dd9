# The surfaces the chain learns on test/bags/museum.bag, as a robot's second visit loads them
# (~surfaces_file) in navigation_scan.test: classify_bag's --report of
#   classify_bag test/bags/museum.bag OUT.bag --map PREFIX --initial-pose "[2.6, 2.0, 0.0]"
# (the map frame of replay.launch with that initial_pose), counts left out.
frame_id: map
surfaces:
  - id: 1
    material: GLASS
    confidence: 0.9557710501419111
    start: [3.9938454639034715, 4.0027407520329144]
    end: [6.9952098589103127, 4.0007182387971829]
    evidence:
      phong_exponent: -0.42549183315167582
      phong_residual: 0.51728911604215577
      phong_samples: 6122
      intensity_factor: 1.4115421002838222
      intensity_factor_spread: 1.3173699921026683
      factor_scans: 94
      reflection_fit: 0
      reflection_tested: 40
      observations: 107
  - id: 2
    material: GLASS
    confidence: 0.75
    start: [3.9985832554842986, 5.4590701667029027]
    end: [3.9992873069565635, 4.0469699944059672]
    evidence:
      phong_exponent: -0.13464196531018655
      phong_residual: 0.45396399188541198
      phong_samples: 1475
      intensity_factor: 0.68227424749163879
      intensity_factor_spread: 0.46124953374329702
      factor_scans: 48
      reflection_fit: 0
      reflection_tested: 40
      observations: 126
  - id: 3
    material: MIRROR
    confidence: 0.9478408539543911
    start: [8.0117377067271303, 11.990251778400422]
    end: [13.030059446637678, 11.985774395960414]
    evidence:
      phong_exponent: -0.538797573072203
      phong_residual: 1.5754054288144879
      phong_samples: 8216
      intensity_factor: 0.93740902474526933
      intensity_factor_spread: 0.074855313747092866
      factor_scans: 117
      reflection_fit: 1
      reflection_tested: 40
      observations: 354
  - id: 4
    material: GLASS
    confidence: 0.60714285714285721
    start: [6.990229742781251, 5.4583734897605591]
    end: [6.9920481812813753, 4.0499887352413628]
    evidence:
      phong_exponent: 0.17151579251188134
      phong_residual: 0.33830328615926808
      phong_samples: 1031
      intensity_factor: 0.58837772397094434
      intensity_factor_spread: 0.31228726851497474
      factor_scans: 22
      reflection_fit: 0.11428571428571428
      reflection_tested: 35
      observations: 132
  - id: 5
    material: GLASS
    confidence: 0.83269230769230773
    start: [11.997375571366661, 6.4892206837670674]
    end: [15.008319935930526, 6.4818188557647662]
    evidence:
      phong_exponent: 0.018901235810024498
      phong_residual: 0.2610594142720658
      phong_samples: 5021
      intensity_factor: 1.1653846153846155
      intensity_factor_spread: 1.5913058203356265
      factor_scans: 155
      reflection_fit: 0
      reflection_tested: 40
      observations: 271
  - id: 7
    material: METAL
    confidence: 0.98621967106334474
    start: [20.004218440837814, 6.9634807411554949]
    end: [19.998362026855546, 3.9676558948318452]
    evidence:
      phong_exponent: 1.9487979554766872
      phong_residual: 0.51853832328507521
      phong_samples: 9171
      intensity_factor: 0.46653639472398634
      intensity_factor_spread: 0.056861411148663832
      factor_scans: 45
      reflection_fit: 1
      reflection_tested: 40
      observations: 107
  - id: 9
    material: GLASS
    confidence: 0.84130434782608698
    start: [15.010332557921716, 7.932638406756614]
    end: [15.002135136710775, 6.527798822971012]
    evidence:
      phong_exponent: -0.17465655377610556
      phong_residual: 0.4061386837080751
      phong_samples: 2953
      intensity_factor: 1.182608695652174
      intensity_factor_spread: 2.4293075270118942
      factor_scans: 84
      reflection_fit: 0
      reflection_tested: 40
      observations: 182
  - id: 10
    material: GLASS
    confidence: 0.91885869565217393
    start: [11.99382339825792, 7.9914106588394258]
    end: [15.024031890177262, 7.9801051107256979]
    evidence:
      phong_exponent: -0.29259566758333078
      phong_residual: 0.4937331790070435
      phong_samples: 6601
      intensity_factor: 1.3377173913043479
      intensity_factor_spread: 1.0117689300247346
      factor_scans: 81
      reflection_fit: 0
      reflection_tested: 40
      observations: 155
  - id: 11
    material: GLASS
    confidence: 0.69565217391304346
    start: [12.002894587583889, 7.946840786215402]
    end: [12.001753074254779, 6.5338373895597108]
    evidence:
      phong_exponent: 0.1061378259408267
      phong_residual: 0.34785525313761867
      phong_samples: 1023
      intensity_factor: 0.6882793017456359
      intensity_factor_spread: 0.34382116460810708
      factor_scans: 28
      reflection_fit: 0.043478260869565216
      reflection_tested: 23
      observations: 125
  - id: 12
    material: MIRROR
    confidence: 0.99872967479674801
    start: [0.00031517501673418609, 5.000899988963468]
    end: [-0.003224314908375301, 3.0134381120409515]
    evidence:
      phong_exponent: 1.0266451664369103
      phong_residual: 0.031842818562525292
      phong_samples: 1089
      intensity_factor: 1.0015243902439024
      intensity_factor_spread: 0.060537398150691146
      factor_scans: 23
      reflection_fit: 1
      reflection_tested: 40
      observations: 27
  - id: 13
    material: GLASS
    confidence: 1
    start: [3.9888345387689785, 5.502921227856536]
    end: [7.0050939590109653, 5.4981458719847636]
    evidence:
      phong_exponent: 0.16300114640613014
      phong_residual: 0.29205915059635468
      phong_samples: 4578
      intensity_factor: 1.6203208556149733
      intensity_factor_spread: 1.756465206434408
      factor_scans: 175
      reflection_fit: 0
      reflection_tested: 40
      observations: 213
