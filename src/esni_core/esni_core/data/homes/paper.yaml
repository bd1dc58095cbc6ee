name: paper
description: 'The paper''s 40x40 home: six sections, doorways, spawn in the bottom-right corner'
resolution: 0.25
origin: [0.0, 0.0]
spawn: [37, 1]
layout: |
  ########################################
  #YYYYYYYYYYY#SSSSSSSSSSSSSSSSSSSSSSSSSS#
  #YYYYYYYYYYY#SSSSSSSSSSSSSSSSSSSSSSSSSS#
  #YYYYYYYYYYY#SSSSSSSSSSSSSSSSSSSSSSSSSS#
  #YYYYYYYYYYYSSSSSSSSSSSSSSSSSSSSSSSSSSS#
  #YYYYYYYYYYYSSSSSSSSSSSSSSSSSSSSSSSSSSS#
  #YYYYYYYYYYY#SSSSSSSSSSSSSSSSSSSSSSSSSS#
  #YYYYYYYYYYY#SSSSSSSSSSSSSSSSSSSSSSSSSS#
  #YYYYYYYYYYY#SSSSSSSSSSSSSSSSSSSSSSSSSS#
  #####YY######SSSSSSSSSSSSSSSSSSSSSSSSSS#
  #BBBBBBBBBBB#SSSSSSSSSSSSSSSSSSSSSSSSSS#
  #BBBBBBBBBBB####SS######################
  #BBBBBBBBBBB#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #BBBBBBBBBBB#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #BBBBBBBBBBB#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #BBBBBBBBBBB#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #BBBBBBBBBBB#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #BBBBBBBBBBB#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #BBBBBBBBBBBKKKKKKKKKK#LLLLLLLLLLLLLLLL#
  #BBBBBBBBBBBKKKKKKKKKK#LLLLLLLLLLLLLLLL#
  #BBBBBBBBBBB#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #BBBBBBBBBBB#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #BBBBBBBBBBB#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #BBBBBBBBBBB#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #BBBBBBBBBBB#KKKKKKKKKLLLLLLLLLLLLLLLLL#
  #BBBBBBBBBBB#KKKKKKKKKLLLLLLLLLLLLLLLLL#
  #BBBBBBBBBBB#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  ######W######KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #WWWWWWWWWWW#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #WWWWWWWWWWW#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #WWWWWWWWWWW#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #WWWWWWWWWWW#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #WWWWWWWWWWW#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #WWWWWWWWWWW#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #WWWWWWWWWWW#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #WWWWWWWWWWW#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #WWWWWWWWWWW#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #WWWWWWWWWWW#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  #WWWWWWWWWWW#KKKKKKKKK#LLLLLLLLLLLLLLLL#
  ########################################
objects:
  - {name: washing_machine, cell: [1, 38]}
  - {name: clothes_rack, cell: [3, 38]}
  - {name: plant, cell: [9, 38]}
  - {name: deck_chair, cell: [1, 31]}
  - {name: desk, cell: [25, 38]}
  - {name: office_chair, cell: [26, 38]}
  - {name: bookshelf, cell: [38, 34]}
  - {name: gas_cooker, cell: [13, 9]}
  - {name: fridge, cell: [13, 3]}
  - {name: sink, cell: [21, 1]}
  - {name: dining_table, cell: [21, 24]}
  - {name: bed, cell: [1, 25]}
  - {name: wardrobe, cell: [1, 15]}
  - {name: toilet, cell: [1, 1]}
  - {name: bathtub, cell: [11, 1]}
  - {name: sofa, cell: [38, 19]}
  - {name: tv, cell: [30, 27]}
  - {name: armchair, cell: [38, 12]}
  - {name: banana, cell: [16, 11]}
  - {name: apple, cell: [18, 9]}
  - {name: orange, cell: [17, 6]}
  - {name: cup, cell: [15, 18]}
  - {name: water_bottle, cell: [19, 25]}
  - {name: computer, cell: [24, 37]}
  - {name: book, cell: [35, 33]}
  - {name: cloth, cell: [4, 23]}
  - {name: medicine, cell: [9, 27]}
  - {name: glasses, cell: [8, 17]}
  - {name: blanket, cell: [3, 19]}
  - {name: toothbrush, cell: [5, 6]}
  - {name: towel, cell: [9, 9]}
  - {name: phone, cell: [30, 17]}
  - {name: remote, cell: [32, 21]}
  - {name: keys, cell: [35, 3]}
  - {name: newspaper, cell: [27, 9]}
