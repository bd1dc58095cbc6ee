# ESNI knowledge base: what the robot knows about homes before it has seen one.
#
# One file, read by the simulator (where to place objects), segmentation (which sections an
# object votes for) and language (every word the parser understands). Names are lower
# snake_case; synonyms are what people say (single or multi-word, any case).
#
# sections.<name>:
#   letter:   the ground-truth letter used for this section in ASCII home layouts
#   synonyms: other words for the section
# objects.<name>:
#   sections: section -> weight in (0, 1]; the weights of one object sum to 1. Voting adds
#             weight / (N * d^2); placement samples a section by these weights.
#   key:      true for a key object: a cell that reaches it without crossing a wall belongs
#             to its (single) section outright (paper: toilet, bed, gas cooker)
#   movable:  true if the robot can carry it; immovable objects (furniture) occupy their cell
#   category: a word that names a group of objects ("some fruit"); empty for none
#   synonyms: other words for the object
# categories.<name>.synonyms: other words for a category

sections:
  kitchen:
    letter: K
    synonyms: [cookhouse, kitchenette, scullery, where i cook, where we cook, where i eat,
               where we eat]
  living_room:
    letter: L
    synonyms: [lounge, sitting room, living area, family room, front room, parlour, parlor,
               tv room, telly room, drawing room, day room, lounge room, where i watch tv,
               where i watch telly, where we watch tv, where we watch telly]
  bedroom:
    letter: B
    synonyms: [bed room, sleeping room, master bedroom, guest room, guest bedroom, spare room,
               spare bedroom, box room, where i sleep, where we sleep]
  studio:
    letter: S
    synonyms: [study, office, workroom, work room, den, library, computer room, where i work]
  bathroom:
    letter: W
    synonyms: [washroom, restroom, toilet room, lavatory, wc, loo, bath room, shower room,
               where i wash, where i have a bath, where i shower, en suite, ensuite, lav, lavvy,
               powder room]
  balcony:
    letter: Y
    synonyms: [terrace, veranda, verandah, patio, porch, deck]

categories:
  fruit:
    synonyms: [fruits, something to eat, snack]
  clothing:
    synonyms: [clothes to wear, garments, something to wear]
  furniture:
    synonyms: []
  appliance:
    synonyms: [appliances]
  electronics:
    synonyms: [gadget, device]
  toiletry:
    synonyms: [toiletries]
  reading:
    synonyms: [something to read, reading material]
  drink:
    synonyms: [something to drink, beverage]

objects:
  # --- key objects -------------------------------------------------------------------------
  toilet:
    sections: {bathroom: 1.0}
    key: true
    movable: false
    category: furniture
    synonyms: [lavatory pan, toilet bowl, commode]
  bed:
    sections: {bedroom: 1.0}
    key: true
    movable: false
    category: furniture
    synonyms: [double bed, single bed]
  gas_cooker:
    sections: {kitchen: 1.0}
    key: true
    movable: false
    category: appliance
    synonyms: [stove, cooker, gas stove, hob, oven, range]
  # --- furniture and appliances (immovable) -------------------------------------------------
  sofa:
    sections: {living_room: 0.85, studio: 0.15}
    key: false
    movable: false
    category: furniture
    synonyms: [couch, settee]
  armchair:
    sections: {living_room: 0.7, bedroom: 0.15, studio: 0.15}
    key: false
    movable: false
    category: furniture
    synonyms: [arm chair, easy chair, recliner]
  tv:
    sections: {living_room: 0.8, bedroom: 0.2}
    key: false
    movable: false
    category: electronics
    synonyms: [television, telly, tv set]
  dining_table:
    sections: {kitchen: 0.6, living_room: 0.4}
    key: false
    movable: false
    category: furniture
    synonyms: [dinner table, kitchen table, table]
  fridge:
    sections: {kitchen: 1.0}
    key: false
    movable: false
    category: appliance
    synonyms: [refrigerator, freezer]
  sink:
    sections: {kitchen: 0.6, bathroom: 0.4}
    key: false
    movable: false
    category: furniture
    synonyms: [basin, wash basin, washbasin]
  bathtub:
    sections: {bathroom: 1.0}
    key: false
    movable: false
    category: furniture
    synonyms: [bath tub, tub, shower]
  desk:
    sections: {studio: 0.85, bedroom: 0.15}
    key: false
    movable: false
    category: furniture
    synonyms: [writing desk, work desk]
  bookshelf:
    sections: {studio: 0.7, living_room: 0.3}
    key: false
    movable: false
    category: furniture
    synonyms: [bookcase, book shelf, shelves]
  wardrobe:
    sections: {bedroom: 1.0}
    key: false
    movable: false
    category: furniture
    synonyms: [closet, cupboard, dresser]
  washing_machine:
    sections: {balcony: 0.6, bathroom: 0.4}
    key: false
    movable: false
    category: appliance
    synonyms: [washer, laundry machine]
  plant:
    sections: {balcony: 0.7, living_room: 0.3}
    key: false
    movable: false
    category: furniture
    synonyms: [plants, flower pot, pot plant, flowers]
  clothes_rack:
    sections: {balcony: 1.0}
    key: false
    movable: false
    category: furniture
    synonyms: [drying rack, clothes horse, clothesline, clothes line]
  deck_chair:
    sections: {balcony: 1.0}
    key: false
    movable: false
    category: furniture
    synonyms: [garden chair, lounger, sun lounger]
  office_chair:
    sections: {studio: 1.0}
    key: false
    movable: false
    category: furniture
    synonyms: [desk chair, swivel chair]
  # --- movable objects ---------------------------------------------------------------------
  apple:
    sections: {kitchen: 0.7, living_room: 0.3}
    key: false
    movable: true
    category: fruit
    synonyms: []
  banana:
    sections: {kitchen: 0.7, living_room: 0.3}
    key: false
    movable: true
    category: fruit
    synonyms: []
  orange:
    sections: {kitchen: 0.7, living_room: 0.3}
    key: false
    movable: true
    category: fruit
    synonyms: [tangerine, mandarin]
  computer:
    sections: {studio: 0.8, bedroom: 0.2}
    key: false
    movable: true
    category: electronics
    synonyms: [laptop, notebook computer, pc]
  cloth:
    sections: {bedroom: 0.6, bathroom: 0.4}
    key: false
    movable: true
    category: clothing
    synonyms: [clothes, clothing, shirt, dress, outfit, laundry]
  toothbrush:
    sections: {bathroom: 1.0}
    key: false
    movable: true
    category: toiletry
    synonyms: [tooth brush, brush teeth, clean teeth]
  towel:
    sections: {bathroom: 0.8, balcony: 0.2}
    key: false
    movable: true
    category: toiletry
    synonyms: [bath towel, hand towel, dry myself, dry hands, dry face]
  cup:
    sections: {kitchen: 0.7, living_room: 0.3}
    key: false
    movable: true
    category: drink
    synonyms: [mug, teacup, coffee cup, cuppa, something to drink out of]
  book:
    sections: {studio: 0.6, bedroom: 0.2, living_room: 0.2}
    key: false
    movable: true
    category: reading
    synonyms: [novel, paperback]
  medicine:
    sections: {bedroom: 0.5, bathroom: 0.3, kitchen: 0.2}
    key: false
    movable: true
    category: toiletry
    synonyms: [pills, medication, medicines, tablets, meds, pill box, painkillers, painkiller,
               pain killers, pain relief, paracetamol, aspirin, ibuprofen, headache,
               prescription]
  phone:
    sections: {living_room: 0.4, bedroom: 0.4, studio: 0.2}
    key: false
    movable: true
    category: electronics
    synonyms: [cellphone, cell phone, mobile, mobile phone, smartphone, telephone]
  remote:
    sections: {living_room: 1.0}
    key: false
    movable: true
    category: electronics
    synonyms: [remote control, tv remote, telly remote, television remote, tv controller,
               controller, clicker, zapper, watch tv with, watch telly with,
               watch television with, thing for tv, thing for telly, thing for television]
  glasses:
    sections: {bedroom: 0.5, studio: 0.3, living_room: 0.2}
    key: false
    movable: true
    category: reading
    synonyms: [spectacles, reading glasses, specs, eyeglasses, bifocals, read with, see with,
               something to read with]
  keys:
    sections: {living_room: 0.6, kitchen: 0.2, bedroom: 0.2}
    key: false
    movable: true
    category: ''
    synonyms: [key, house keys, car keys, keyring]
  water_bottle:
    sections: {kitchen: 0.5, bedroom: 0.3, studio: 0.2}
    key: false
    movable: true
    category: drink
    synonyms: [water, bottle, bottle of water, drinking water, drink of water, glass of water]
  blanket:
    sections: {bedroom: 0.6, living_room: 0.4}
    key: false
    movable: true
    category: ''
    synonyms: [quilt, duvet, throw, rug, keep warm]
  newspaper:
    sections: {living_room: 0.6, balcony: 0.2, studio: 0.2}
    key: false
    movable: true
    category: reading
    synonyms: [paper, news paper, magazine]

# rooms: priors for naming the rooms of a home jointly (esni_core.room_types), in log-odds
# (nats) where not a probability. They describe homes in general, never one home.
#   sections.<name>.area_m2, area_spread: the floor area is log-normal with this median and
#       this standard deviation of ln(area). Medians from the usual sizes in floor-plan
#       standards (Neufert, Architects' Data; the UK Nationally Described Space Standard,
#       2015: a double bedroom 11.5 m², a single 7.5 m²); the spreads are wide on purpose.
#   count: P(a home has 0, 1, 2, ... rooms of this kind): one kitchen and one living room,
#       one to three bedrooms and bathrooms, a studio or a balcony often none. The list is
#       log-concave (each ratio P(n+1)/P(n) no larger than the last), as the joint naming
#       needs; more rooms than listed cost more still.
#   hub: the log-odds when the room is the one most other rooms open onto (a living room or
#       a hall, rarely a bathroom).
#   narrow: the log-odds when the room is shaped like a corridor: no circle of radius
#       narrow_m fits in it, or its area is more than corridor_ratio squares of its width
#       (the diameter of the largest circle that fits).
#   no_section: the same for corridors, halls, storage and other space with no section.
#   object_floor: P(an object stands in a room its weights give no share to);
#   key_floor: the same for a key object (a bed, a toilet, a gas cooker): the paper's rule
#       that a key object decides its room, kept as a very small chance of an exception.
#   movable: how much a movable object's evidence counts (people carry them about).
#   empty_room: the log-odds against any section for a room with no object in it.
#   object_in_no_section: P(an object stands in a corridor or a hall).
#   split: the log-odds against calling one room with no wall inside two sections (an
#       open-plan kitchen and living room), paid once per split;
#   open_boundary: and per metre of the line between the two, so that a split follows
#       the narrowing between the parts rather than cutting across open floor.
#   keep: while the robot explores, the log-odds for the name a room had in the last map
#       (in proportion to the share of its cells that had it): a room does not change its
#       name back and forth on thin evidence, yet does when the evidence says so.
rooms:
  sections:
    kitchen: {area_m2: 10.0, area_spread: 0.6, count: [0.1, 0.85, 0.05]}
    living_room: {area_m2: 22.0, area_spread: 0.6, count: [0.15, 0.8, 0.05], hub: 1.0}
    bedroom: {area_m2: 12.0, area_spread: 0.45, count: [0.1, 0.35, 0.3, 0.2, 0.05]}
    studio: {area_m2: 9.0, area_spread: 0.5, count: [0.6, 0.35, 0.05]}
    bathroom: {area_m2: 4.5, area_spread: 0.55, count: [0.05, 0.5, 0.3, 0.15], hub: -1.0}
    balcony: {area_m2: 5.0, area_spread: 0.8, count: [0.5, 0.35, 0.15], narrow: 0.5}
  no_section: {area_m2: 4.0, area_spread: 1.2, hub: 0.5, narrow: 1.5}
  narrow_m: 0.8
  corridor_ratio: 3.0
  object_floor: 0.05
  key_floor: 0.002
  movable: 0.5
  empty_room: 4.0
  object_in_no_section: 0.05
  split: 2.0
  open_boundary: 0.5
  keep: 1.5
