name: flat
description: 'A small 20x16 flat: bedroom, bathroom and kitchen off one living room'
resolution: 0.25
origin: [0.0, 0.0]
spawn: [18, 1]
layout: |
  ####################
  #BBBBBBBB#WWWW#KKKK#
  #BBBBBBBB#WWWW#KKKK#
  #BBBBBBBB#WWWW#KKKK#
  #BBBBBBBB#WWWW#KKKK#
  #BBBBBBBB#WWWW#KKKK#
  #BBBBBBBB#WWWW#KKKK#
  #BBBBBBBB#WWWW#KKKK#
  ####B######W####KK##
  #LLLLLLLLLLLLLLLLLL#
  #LLLLLLLLLLLLLLLLLL#
  #LLLLLLLLLLLLLLLLLL#
  #LLLLLLLLLLLLLLLLLL#
  #LLLLLLLLLLLLLLLLLL#
  #LLLLLLLLLLLLLLLLLL#
  ####################
objects:
  - {name: gas_cooker, cell: [15, 9]}
  - {name: bed, cell: [6, 14]}
  - {name: toilet, cell: [13, 9]}
  - {name: sofa, cell: [18, 4]}
  - {name: armchair, cell: [6, 8]}
  - {name: tv, cell: [3, 1]}
  - {name: dining_table, cell: [18, 8]}
  - {name: fridge, cell: [17, 14]}
  - {name: sink, cell: [18, 11]}
  - {name: bathtub, cell: [10, 10]}
  - {name: desk, cell: [8, 14]}
  - {name: bookshelf, cell: [11, 1]}
  - {name: wardrobe, cell: [8, 11]}
  - {name: washing_machine, cell: [13, 8]}
  - {name: plant, cell: [18, 2]}
  - {name: apple, cell: [17, 1]}
  - {name: banana, cell: [15, 10]}
  - {name: orange, cell: [17, 9]}
  - {name: computer, cell: [4, 14]}
  - {name: cloth, cell: [1, 13]}
  - {name: toothbrush, cell: [12, 14]}
  - {name: towel, cell: [13, 12]}
  - {name: cup, cell: [16, 14]}
  - {name: book, cell: [7, 11]}
  - {name: medicine, cell: [10, 14]}
  - {name: phone, cell: [7, 10]}
  - {name: remote, cell: [3, 3]}
  - {name: glasses, cell: [4, 9]}
  - {name: keys, cell: [5, 5]}
  - {name: water_bottle, cell: [18, 9]}
  - {name: blanket, cell: [5, 10]}
  - {name: newspaper, cell: [12, 2]}
