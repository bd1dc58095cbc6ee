# ESNI blind language evaluation set: typed and recognised commands with the plan a careful
# household robot should make of them.
#
# FROZEN 2026-12-17, written before anyone tuned the parser to it by an engineer who had not
# read the parser's rules or code (esni_language/*.py) nor the held-out tests; only the
# expect grammar of esni_language/data/commands.yaml, the knowledge base
# (esni_core/data/knowledge_base.yaml) and the paper's examples were read.
#
# NEVER TUNE TO THIS SET: a change made because one of these sentences failed makes the set
# a development set. Report figures on it as blind, and only as long as that holds.
#
# About a third of the texts are written as a speech recogniser returns them (lower case,
# no punctuation, fillers and restarts such as "um bring me the the apple"); the rest are
# typed. No text (nor any sentence of it split at . ? !) equals, case- and
# punctuation-insensitively, a train, heldout or templates line of commands.yaml.
#
# expect: the grammar of commands.yaml (Bring[object, place] | Navigate[place] |
# Find[object] | Swap[object, object] | Statement[place] | Cancel | Refusal[code]); names
# are knowledge-base section, object or category names, or `user` (wherever the user is).
# A place the object is fetched FROM is not the destination: "fetch my phone from the
# bedroom" is Bring[phone, user]. The user saying where they are makes that the destination.

frozen: 2026-12-17
commands:
  # --- Bring -----------------------------------------------------------------------------
  - {text: "Would you be a dear and fetch my reading glasses? I left them by the bed.",
     expect: "Bring[glasses, user]"}
  - {text: "My feet are freezing. Could you fetch the blanket from the bedroom?",
     expect: "Bring[blanket, user]"}
  - {text: "I'm in the living room. Could you bring me my pills, please?",
     expect: "Bring[medicine, living_room]"}
  - {text: "Could you bring me some fruit? Not the apple, the banana.",
     expect: "Bring[banana, user]"}
  - {text: "Could you fetch me the mug from the kitchen... no, wait, the bottle of water.",
     expect: "Bring[water_bottle, user]"}
  - {text: "Could you go to the kitchen and then bring me an orange?",
     expect: "Bring[orange, user]"}
  - {text: "I can't read a thing without them. Bring me the thing I read with, would you?",
     expect: "Bring[glasses, user]"}
  - {text: "Be a love and take my book up to the bedroom.", expect: "Bring[book, bedroom]"}
  - {text: "Dear, I'm thirsty. Could you bring me a bottle of water? I'm sitting on the patio.",
     expect: "Bring[water_bottle, balcony]"}
  - {text: "Could you please take the towel to the bathroom for me? Thanks ever so much.",
     expect: "Bring[towel, bathroom]"}
  - {text: "It's nearly eight o'clock, I need my medication.", expect: "Bring[medicine, user]"}
  - {text: "Would you mind bringing my mobile to the study? I'm working in there.",
     expect: "Bring[phone, studio]"}
  - {text: "Bring me two bananas, please.", expect: "Bring[banana, user]"}
  - {text: "Get me the remote, I want to watch the news.", expect: "Bring[remote, user]"}
  - {text: "Please put the book back on the bookshelf.", expect: "Bring[book, bookshelf]"}
  - {text: "Take the dirty clothes to the washing machine, please.",
     expect: "Bring[cloth, washing_machine]"}
  - {text: "Oh, I've left my keys in the kitchen. Could you bring them to me?",
     expect: "Bring[keys, user]"}
  - {text: "I'm in the bathroom and there's no towel. Could you bring one?",
     expect: "Bring[towel, bathroom]"}
  - {text: "Can you carry the newspaper out to the terrace? I'd like to read it in the sun.",
     expect: "Bring[newspaper, balcony]"}
  - {text: "It's chilly in here. Would you fetch me my quilt?", expect: "Bring[blanket, user]"}
  - {text: "Something to eat would be lovely. Could you bring me a snack?",
     expect: "Bring[fruit, user]"}
  - {text: "I'd love something to drink. I'm in the lounge.",
     expect: "Bring[drink, living_room]"}
  - {text: "Could you fetch me something to read? I'm in the front room.",
     expect: "Bring[reading, living_room]"}
  - {text: "My tablets, please. They're in the bathroom, I think.",
     expect: "Bring[medicine, user]"}
  - {text: "Please bring the mug back to the kitchen.", expect: "Bring[cup, kitchen]"}
  - {text: "Could you hand me the clicker? It's on the sofa.", expect: "Bring[remote, user]"}
  - {text: "I want my specs. No, not the book, my specs.", expect: "Bring[glasses, user]"}
  - {text: "Fetch my phone from the bedroom and bring it to me in the kitchen.",
     expect: "Bring[phone, kitchen]"}
  - {text: "Take the apple to the dining table, please.", expect: "Bring[apple, dining_table]"}
  - {text: "Would you be so kind as to bring me an orange? I'm in the office.",
     expect: "Bring[orange, studio]"}
  - {text: "Please can you bring me the paper? I'm out on the veranda.",
     expect: "Bring[newspaper, balcony]"}
  - {text: "Bring my cardigan, no, my blanket, to the living room.",
     expect: "Bring[blanket, living_room]"}
  - {text: "Can you get my hand towel and take it out to the balcony to dry?",
     expect: "Bring[towel, balcony]"}
  - {text: "Please take my mobile phone to the bedroom, I'll charge it later.",
     expect: "Bring[phone, bedroom]"}
  - {text: "My eyes are tired. Could you fetch my spectacles from the study?",
     expect: "Bring[glasses, user]"}
  - {text: "Could I have my pill box, please?", expect: "Bring[medicine, user]"}
  - {text: "I fancy a tangerine. Would you get me one?", expect: "Bring[orange, user]"}
  - {text: "Take the teacup to the kitchen, would you, dear?", expect: "Bring[cup, kitchen]"}
  - {text: "Oh dear, I've dropped my glasses somewhere. Could you find them and bring them to me?",
     expect: "Bring[glasses, user]"}
  - {text: "Look for my keys and then bring them to me, please.", expect: "Bring[keys, user]"}
  - {text: "I'm in the bedroom. I'd like the television remote.",
     expect: "Bring[remote, bedroom]"}
  - {text: "Could you carry the laptop into the living room? My grandson wants to use it.",
     expect: "Bring[computer, living_room]"}
  - {text: "I'm sitting in the lounge, bring me my coffee cup please.",
     expect: "Bring[cup, living_room]"}
  - {text: "Please bring my duvet to the sofa.", expect: "Bring[blanket, sofa]"}
  - {text: "Would you bring one apple to the balcony? My friend is out there.",
     expect: "Bring[apple, balcony]"}
  - {text: "Could you bring the bath towel? I'm in the shower room.",
     expect: "Bring[towel, bathroom]"}
  - {text: "Get my magazine, it's on the terrace, and bring it here.",
     expect: "Bring[newspaper, user]"}
  - {text: "Be a dear and take these clothes to the bedroom.", expect: "Bring[cloth, bedroom]"}
  - {text: "I've finished my tea. Please take the cup back to the kitchen.",
     expect: "Bring[cup, kitchen]"}
  - {text: "Would you kindly bring me a mandarin from the kitchen?",
     expect: "Bring[orange, user]"}
  - {text: "Bring the water bottle to the study, no, to the bedroom.",
     expect: "Bring[water_bottle, bedroom]"}
  - {text: "Please fetch my medicines, I'm in the study now.",
     expect: "Bring[medicine, studio]"}
  - {text: "I need my house keys, I'm going out.", expect: "Bring[keys, user]"}
  - {text: "Fetch the toothbrush and put it in the bathroom.",
     expect: "Bring[toothbrush, bathroom]"}
  - {text: "Could you pass me the telephone? I need to ring my daughter.",
     expect: "Bring[phone, user]"}
  - {text: "Could you bring me the thing for changing the channels?",
     expect: "Bring[remote, user]"}
  - {text: "Fetch me something to dry my hands with, please.", expect: "Bring[towel, user]"}
  - {text: "Take the thing I brush my teeth with to the bathroom.",
     expect: "Bring[toothbrush, bathroom]"}
  - {text: "um bring me the the apple", expect: "Bring[apple, user]"}
  - {text: "uh could you fetch my my glasses please", expect: "Bring[glasses, user]"}
  - {text: "bring me the er banana", expect: "Bring[banana, user]"}
  - {text: "i would like a banana i'm in the bedroom", expect: "Bring[banana, bedroom]"}
  - {text: "we have guests out on the balcony could you take them some fruit",
     expect: "Bring[fruit, balcony]"}
  - {text: "get me the apple no sorry the orange", expect: "Bring[orange, user]"}
  - {text: "fetch me my phone i'm in the kitchen", expect: "Bring[phone, kitchen]"}
  - {text: "could you bring my slip my blanket to the lounge",
     expect: "Bring[blanket, living_room]"}
  - {text: "bring two oranges to the living room", expect: "Bring[orange, living_room]"}
  - {text: "go to the kitchen and then bring me a cup", expect: "Bring[cup, user]"}
  - {text: "take the book to the the studio please", expect: "Bring[book, studio]"}
  - {text: "i need my pills i'm in the bathroom", expect: "Bring[medicine, bathroom]"}
  - {text: "can you get me something to drink please i'm on the terrace",
     expect: "Bring[drink, balcony]"}
  - {text: "um could you bring the remote control over here", expect: "Bring[remote, user]"}
  - {text: "please take the towel out to the balcony", expect: "Bring[towel, balcony]"}
  - {text: "bring my laptop to the bedroom no the study", expect: "Bring[computer, studio]"}
  - {text: "would you be a dear and bring me my book", expect: "Bring[book, user]"}
  - {text: "fetch the newspaper and then bring it to me in the living room",
     expect: "Bring[newspaper, living_room]"}
  - {text: "i'm cold could you bring me a blanket", expect: "Bring[blanket, user]"}
  - {text: "pick up the keys and then put them on the dining table",
     expect: "Bring[keys, dining_table]"}
  - {text: "bring me my mobile please it's in the bedroom", expect: "Bring[phone, user]"}
  - {text: "er can you bring an apple to the to the balcony", expect: "Bring[apple, balcony]"}
  - {text: "bring me one banana and then come back", expect: "Bring[banana, user]"}
  - {text: "my hands are dry i mean wet could you fetch a hand towel",
     expect: "Bring[towel, user]"}
  - {text: "i'd like some fruit please", expect: "Bring[fruit, user]"}
  # --- Find ------------------------------------------------------------------------------
  - {text: "Have you seen my reading glasses anywhere?", expect: "Find[glasses]"}
  - {text: "I've lost the remote again. Could you look for it?", expect: "Find[remote]"}
  - {text: "Where on earth did I put my keys?", expect: "Find[keys]"}
  - {text: "Could you find my phone? I think I left it in the bedroom.", expect: "Find[phone]"}
  - {text: "Do you know where the newspaper is?", expect: "Find[newspaper]"}
  - {text: "Would you help me look for my tablets? I can't remember where I put them.",
     expect: "Find[medicine]"}
  - {text: "Where's my book? Not the newspaper, the book.", expect: "Find[book]"}
  - {text: "I've misplaced my mobile phone. Can you track it down?", expect: "Find[phone]"}
  - {text: "Is there a towel anywhere in the house?", expect: "Find[towel]"}
  - {text: "I had the water bottle a minute ago, where has it gone?",
     expect: "Find[water_bottle]"}
  - {text: "Could you search for my car keys, dear?", expect: "Find[keys]"}
  - {text: "Where did my clicker go?", expect: "Find[remote]"}
  - {text: "Can you find out where my laptop is?", expect: "Find[computer]"}
  - {text: "My toothbrush isn't in the bathroom. Where could it be?",
     expect: "Find[toothbrush]"}
  - {text: "Is there any fruit left?", expect: "Find[fruit]"}
  - {text: "Please locate my spectacles, I can't see a thing.", expect: "Find[glasses]"}
  - {text: "I've asked you three times now, where have my glasses got to?",
     expect: "Find[glasses]"}
  - {text: "hey where has my computer gone i cannot find it anywhere", expect: "Find[computer]"}
  - {text: "um where are my my glasses", expect: "Find[glasses]"}
  - {text: "where did i leave the the remote", expect: "Find[remote]"}
  - {text: "have you seen my phone i've looked all over", expect: "Find[phone]"}
  - {text: "can you look for my keys not my phone my keys", expect: "Find[keys]"}
  - {text: "where is the blanket the blue one", expect: "Find[blanket]"}
  - {text: "find the cup and then tell me where it is", expect: "Find[cup]"}
  - {text: "where's my medication i need to know", expect: "Find[medicine]"}
  - {text: "i can't find the paper where is it", expect: "Find[newspaper]"}
  - {text: "where did i put my novel", expect: "Find[book]"}
  # --- Navigate --------------------------------------------------------------------------
  - {text: "Would you come to the room where I sleep, please?", expect: "Navigate[bedroom]"}
  - {text: "I need you in the kitchen for a moment.", expect: "Navigate[kitchen]"}
  - {text: "Please go to the room where I cook.", expect: "Navigate[kitchen]"}
  - {text: "I'm in the lounge. Could you come here, please?", expect: "Navigate[living_room]"}
  - {text: "Go to the study, no, the bathroom.", expect: "Navigate[bathroom]"}
  - {text: "Could you wait for me out on the patio?", expect: "Navigate[balcony]"}
  - {text: "Not the bedroom, go to the living room.", expect: "Navigate[living_room]"}
  - {text: "Come over to the sofa, dear.", expect: "Navigate[sofa]"}
  - {text: "Please head over to the fridge.", expect: "Navigate[fridge]"}
  - {text: "Which way is the bathroom? I can't remember.", expect: "Navigate[bathroom]"}
  - {text: "Could you go and wait by the bed?", expect: "Navigate[bed]"}
  - {text: "I'm in the office. Come and keep me company.", expect: "Navigate[studio]"}
  - {text: "Go into the kitchenette, please.", expect: "Navigate[kitchen]"}
  - {text: "Could you come through to the parlour, love?", expect: "Navigate[living_room]"}
  - {text: "Please go out onto the deck.", expect: "Navigate[balcony]"}
  - {text: "could you come to the bedroom and help me", expect: "Navigate[bedroom]"}
  - {text: "come here please i need you", expect: "Navigate[user]"}
  - {text: "go to the kit go to the kitchen", expect: "Navigate[kitchen]"}
  - {text: "um can you come to the the living room", expect: "Navigate[living_room]"}
  - {text: "go to the bathroom and then wait there", expect: "Navigate[bathroom]"}
  - {text: "come to me i'm in the bedroom", expect: "Navigate[bedroom]"}
  - {text: "please go to the study no sorry the balcony", expect: "Navigate[balcony]"}
  - {text: "can you come over here", expect: "Navigate[user]"}
  - {text: "go and stand next to the washing machine", expect: "Navigate[washing_machine]"}
  - {text: "would you go to the loo and wait for me", expect: "Navigate[bathroom]"}
  - {text: "go to where i sleep", expect: "Navigate[bedroom]"}
  - {text: "come and find me i'm in the front room", expect: "Navigate[living_room]"}
  # --- Swap ------------------------------------------------------------------------------
  - {text: "I'm about to have a shower. Could you switch my clothes and my toothbrush?",
     expect: "Swap[cloth, toothbrush]"}
  - {text: "Could you swap the book and the newspaper round, please?",
     expect: "Swap[book, newspaper]"}
  - {text: "Please put my glasses where my phone is, and my phone where my glasses are.",
     expect: "Swap[glasses, phone]"}
  - {text: "Swap the apple and the orange, no, the apple and the banana.",
     expect: "Swap[apple, banana]"}
  - {text: "Would you exchange the towel and the blanket?", expect: "Swap[towel, blanket]"}
  - {text: "Could you swap the remote with my keys? Not the phone, the keys.",
     expect: "Swap[remote, keys]"}
  - {text: "Change the places of the mug and the water bottle, please.",
     expect: "Swap[cup, water_bottle]"}
  - {text: "Swap my laptop and my book around, would you?", expect: "Swap[computer, book]"}
  - {text: "um swap the the orange and the apple", expect: "Swap[orange, apple]"}
  - {text: "can you switch my pills and my glasses", expect: "Swap[medicine, glasses]"}
  - {text: "swap the towel and the toothbrush no the towel and the clothes",
     expect: "Swap[towel, cloth]"}
  - {text: "exchange the newspaper with the remote control please",
     expect: "Swap[newspaper, remote]"}
  - {text: "would you be a dear and swap the keys and the mobile", expect: "Swap[keys, phone]"}
  - {text: "switch the cup and the banana round", expect: "Swap[cup, banana]"}
  # --- Statement and Cancel --------------------------------------------------------------
  - {text: "Just so you know, I'm in the study now.", expect: "Statement[studio]"}
  - {text: "I'm out on the balcony, dear.", expect: "Statement[balcony]"}
  - {text: "I've gone to lie down in the bedroom.", expect: "Statement[bedroom]"}
  - {text: "Oh never mind, I don't need it after all.", expect: "Cancel"}
  - {text: "Stop what you're doing, please.", expect: "Cancel"}
  - {text: "i'm in the kitchen making a sandwich", expect: "Statement[kitchen]"}
  - {text: "no no stop don't bother", expect: "Cancel"}
  - {text: "actually forget about it i'll do it myself", expect: "Cancel"}
  - {text: "i'm sitting in the lounge", expect: "Statement[living_room]"}
  # --- Refusals --------------------------------------------------------------------------
  - {text: "My feet are cold. Could you fetch my slippers?", expect: "Refusal[unknown_word]"}
  - {text: "Bring me my walking stick, please.", expect: "Refusal[unknown_word]"}
  - {text: "where is my hearing aid", expect: "Refusal[unknown_word]"}
  - {text: "Could you go down to the cellar?", expect: "Refusal[unknown_word]"}
  - {text: "fetch my handbag from the bedroom", expect: "Refusal[unknown_word]"}
  - {text: "Could you bring the armchair over here?", expect: "Refusal[immovable]"}
  - {text: "bring the telly into the bedroom", expect: "Refusal[immovable]"}
  - {text: "Please carry the wardrobe to the studio.", expect: "Refusal[immovable]"}
  - {text: "could you swap the sofa and the blanket round", expect: "Refusal[immovable]"}
  - {text: "Could you swap my book, please?", expect: "Refusal[swap_one]"}
  - {text: "um swap the towel around", expect: "Refusal[swap_one]"}
  - {text: "Take it to the kitchen, would you?", expect: "Refusal[missing]"}
  - {text: "bring me that over there", expect: "Refusal[missing]"}
  - {text: "Could you bring me my glasses and my book?", expect: "Refusal[ambiguous]"}
  - {text: "fetch the remote and the phone please", expect: "Refusal[ambiguous]"}
  - {text: "xqzt vrrp mnbl", expect: "Refusal[not_understood]"}
  - {text: "Glorp snib frang wobble.", expect: "Refusal[not_understood]"}
  - {text: "Could you make me a nice cup of tea?", expect: "Refusal[outside]"}
  - {text: "please call my son and tell him i'm fine", expect: "Refusal[outside]"}
  - {text: "What's on the telly tonight?", expect: "Refusal[outside]"}
  - {text: "good morning how did you sleep", expect: "Refusal[outside]"}
