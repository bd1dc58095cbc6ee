# ESNI command corpus: what people say to the robot, with the result the parser must give.
#
# `train` teaches the intent classifier (NaiveBayes) and the tagger which words are command
# words; `heldout` is scored by the tests only: nothing trains on it, and no text is in both.
# Object, place and category words are NOT listed here: they come from the knowledge base
# (esni_core/data/knowledge_base.yaml). `templates` give the speech recogniser's language
# model its sentence shapes ({object}, {place} and {category} are filled from the knowledge
# base).
#
# expect: Bring[object, place] | Navigate[place] | Find[object] | Swap[object, object]
#         | Statement[place] (the user says where they are) | Cancel
#         | Refusal[code] with code one of: empty, not_understood, outside, unknown_word,
#           immovable, swap_one, missing, ambiguous, too_long
# A place is a section name, `user` (wherever the user is) or, for Bring and Navigate, an
# object to go to.

train:
  # --- the paper's examples ----------------------------------------------------------------
  - {text: "I want an banana. I am at bedroom", expect: "Bring[banana, bedroom]"}
  - {text: "Can you come to my bedroom to serve me?", expect: "Navigate[bedroom]"}
  - {text: "Hey, where is my computer? I can't find it.", expect: "Find[computer]"}
  - {text: "Hey, I want to take a shower. Can you swap my cloth and toothbrush?",
     expect: "Swap[cloth, toothbrush]"}
  - {text: "There are guests in the balcony, can you carry some fruits to serve our guests?",
     expect: "Bring[fruit, balcony]"}
  # --- Bring ---------------------------------------------------------------------------------
  - {text: "bring me a banana", expect: "Bring[banana, user]"}
  - {text: "Bring me the apple please", expect: "Bring[apple, user]"}
  - {text: "please bring my glasses to the living room", expect: "Bring[glasses, living_room]"}
  - {text: "fetch my phone", expect: "Bring[phone, user]"}
  - {text: "could you fetch the remote for me", expect: "Bring[remote, user]"}
  - {text: "get me a cup", expect: "Bring[cup, user]"}
  - {text: "can you get me some water", expect: "Bring[water_bottle, user]"}
  - {text: "I need my medicine", expect: "Bring[medicine, user]"}
  - {text: "I need my pills, I am in the bedroom", expect: "Bring[medicine, bedroom]"}
  - {text: "I would like an orange", expect: "Bring[orange, user]"}
  - {text: "I want the newspaper", expect: "Bring[newspaper, user]"}
  - {text: "carry the book to the studio", expect: "Bring[book, studio]"}
  - {text: "take the towel to the bathroom", expect: "Bring[towel, bathroom]"}
  - {text: "take my blanket to the bedroom please", expect: "Bring[blanket, bedroom]"}
  - {text: "move the cup to the kitchen", expect: "Bring[cup, kitchen]"}
  - {text: "put the keys in the living room", expect: "Bring[keys, living_room]"}
  - {text: "deliver the newspaper to the balcony", expect: "Bring[newspaper, balcony]"}
  - {text: "hand me the remote", expect: "Bring[remote, user]"}
  - {text: "pass me my phone", expect: "Bring[phone, user]"}
  - {text: "give me the book", expect: "Bring[book, user]"}
  - {text: "grab me an apple", expect: "Bring[apple, user]"}
  - {text: "grab the towel and bring it to the bathroom", expect: "Bring[towel, bathroom]"}
  - {text: "pick up the book and bring it here", expect: "Bring[book, user]"}
  - {text: "could you bring some fruit to the kitchen", expect: "Bring[fruit, kitchen]"}
  - {text: "I am hungry, bring me something to eat", expect: "Bring[fruit, user]"}
  - {text: "I'm thirsty, could you get me something to drink", expect: "Bring[drink, user]"}
  - {text: "bring me something to read", expect: "Bring[reading, user]"}
  - {text: "hey robot, could you possibly bring me my laptop", expect: "Bring[computer, user]"}
  - {text: "robot, bring the laptop to the study", expect: "Bring[computer, studio]"}
  - {text: "I am in the study. Could you bring me my computer?", expect: "Bring[computer, studio]"}
  - {text: "I'm in the lounge, please bring me the tv remote", expect: "Bring[remote, living_room]"}
  - {text: "bring the book from the studio to the bedroom", expect: "Bring[book, bedroom]"}
  - {text: "bring the cup from the living room to the kitchen", expect: "Bring[cup, kitchen]"}
  - {text: "take the towel from the balcony to the washroom", expect: "Bring[towel, bathroom]"}
  - {text: "bring me the remote from the sofa", expect: "Bring[remote, user]"}
  - {text: "get the phone off the desk and bring it to me", expect: "Bring[phone, user]"}
  - {text: "bring my glasses here", expect: "Bring[glasses, user]"}
  - {text: "bring the apple over here", expect: "Bring[apple, user]"}
  - {text: "please bring a banana to the terrace", expect: "Bring[banana, balcony]"}
  - {text: "can you carry the blanket to the lounge", expect: "Bring[blanket, living_room]"}
  - {text: "brng me a banan in the bedrom", expect: "Bring[banana, bedroom]"}
  - {text: "brin me the appel", expect: "Bring[apple, user]"}
  - {text: "bring the bananas to the kitchen", expect: "Bring[banana, kitchen]"}
  - {text: "bring me the apples", expect: "Bring[apple, user]"}
  - {text: "BRING ME MY PHONE", expect: "Bring[phone, user]"}
  - {text: "  bring   me   the   cup  ", expect: "Bring[cup, user]"}
  - {text: "bring the towel to the bath-room", expect: "Bring[towel, bathroom]"}
  - {text: "don't bring the apple, bring the banana", expect: "Bring[banana, user]"}
  - {text: "bring the banana, not the apple", expect: "Bring[banana, user]"}
  - {text: "bring the apple to the kitchen, no, to the bedroom", expect: "Bring[apple, bedroom]"}
  - {text: "bring me the cup, actually the book", expect: "Bring[book, user]"}
  - {text: "I don't want the orange, I want an apple", expect: "Bring[apple, user]"}
  - {text: "I would love a cup of tea, bring me a mug", expect: "Bring[cup, user]"}
  - {text: "the guests in the living room need something to drink", expect: "Bring[drink, living_room]"}
  - {text: "my friends are on the patio, take them some fruit", expect: "Bring[fruit, balcony]"}
  - {text: "we are in the kitchen, bring us the phone", expect: "Bring[phone, kitchen]"}
  - {text: "could you bring my specs to the bedroom", expect: "Bring[glasses, bedroom]"}
  - {text: "fetch the mobile from the bedroom", expect: "Bring[phone, user]"}
  - {text: "bring my clothes to the bathroom", expect: "Bring[cloth, bathroom]"}
  - {text: "I need a towel in the bathroom", expect: "Bring[towel, bathroom]"}
  - {text: "I need my toothbrush", expect: "Bring[toothbrush, user]"}
  - {text: "bring the newspaper to me on the balcony", expect: "Bring[newspaper, balcony]"}
  - {text: "would you mind bringing me a book", expect: "Bring[book, user]"}
  - {text: "kindly take the cup to the kitchen", expect: "Bring[cup, kitchen]"}
  - {text: "please get my medication", expect: "Bring[medicine, user]"}
  - {text: "can I have an apple", expect: "Bring[apple, user]"}
  - {text: "let me have the remote control", expect: "Bring[remote, user]"}
  - {text: "go get my keys", expect: "Bring[keys, user]"}
  - {text: "go and fetch the newspaper", expect: "Bring[newspaper, user]"}
  - {text: "bring me a drink", expect: "Bring[drink, user]"}
  - {text: "return the book to the studio", expect: "Bring[book, studio]"}
  - {text: "I'm lying in bed, bring me my glasses", expect: "Bring[glasses, bedroom]"}
  - {text: "could you take the blanket to the sofa", expect: "Bring[blanket, sofa]"}
  # --- Navigate ------------------------------------------------------------------------------
  - {text: "go to the kitchen", expect: "Navigate[kitchen]"}
  - {text: "Go to the bedroom please", expect: "Navigate[bedroom]"}
  - {text: "navigate to the balcony", expect: "Navigate[balcony]"}
  - {text: "move to the living room", expect: "Navigate[living_room]"}
  - {text: "head to the studio", expect: "Navigate[studio]"}
  - {text: "drive to the bathroom", expect: "Navigate[bathroom]"}
  - {text: "come here", expect: "Navigate[user]"}
  - {text: "come to me", expect: "Navigate[user]"}
  - {text: "come over here please", expect: "Navigate[user]"}
  - {text: "please come to the kitchen", expect: "Navigate[kitchen]"}
  - {text: "can you come to the lounge", expect: "Navigate[living_room]"}
  - {text: "I am in the bedroom, come here", expect: "Navigate[bedroom]"}
  - {text: "I need you in the kitchen", expect: "Navigate[kitchen]"}
  - {text: "I need help in the bathroom", expect: "Navigate[bathroom]"}
  - {text: "could you help me in the studio", expect: "Navigate[studio]"}
  - {text: "take me to the balcony", expect: "Navigate[balcony]"}
  - {text: "show me the way to the bathroom", expect: "Navigate[bathroom]"}
  - {text: "lead me to the kitchen", expect: "Navigate[kitchen]"}
  - {text: "go into the washroom", expect: "Navigate[bathroom]"}
  - {text: "return to the living room", expect: "Navigate[living_room]"}
  - {text: "go back to the kitchen", expect: "Navigate[kitchen]"}
  - {text: "wait for me in the bedroom", expect: "Navigate[bedroom]"}
  - {text: "go to the fridge", expect: "Navigate[fridge]"}
  - {text: "go over to the sofa", expect: "Navigate[sofa]"}
  - {text: "move next to the bed", expect: "Navigate[bed]"}
  - {text: "go to the kichen", expect: "Navigate[kitchen]"}
  - {text: "go to the livingroom", expect: "Navigate[living_room]"}
  - {text: "go to the living-room", expect: "Navigate[living_room]"}
  - {text: "not the kitchen, go to the bedroom", expect: "Navigate[bedroom]"}
  - {text: "go to the kitchen. No, go to the studio", expect: "Navigate[studio]"}
  - {text: "go to the balcony, I mean the terrace... no, the bedroom", expect: "Navigate[bedroom]"}
  - {text: "can you go to the office", expect: "Navigate[studio]"}
  - {text: "visit the bedroom", expect: "Navigate[bedroom]"}
  - {text: "hurry to the bathroom", expect: "Navigate[bathroom]"}
  - {text: "I'm on the terrace, come and keep me company", expect: "Navigate[balcony]"}
  - {text: "come to my room", expect: "Navigate[user]"}
  - {text: "where is the bathroom", expect: "Navigate[bathroom]"}
  - {text: "patrol the living room", expect: "Navigate[living_room]"}
  - {text: "could you check on the kitchen", expect: "Navigate[kitchen]"}
  # --- Find ----------------------------------------------------------------------------------
  - {text: "where is my phone", expect: "Find[phone]"}
  - {text: "where are my keys", expect: "Find[keys]"}
  - {text: "Where did I leave my glasses?", expect: "Find[glasses]"}
  - {text: "find my keys", expect: "Find[keys]"}
  - {text: "find the remote", expect: "Find[remote]"}
  - {text: "can you find my book", expect: "Find[book]"}
  - {text: "please look for my phone", expect: "Find[phone]"}
  - {text: "search for the laptop", expect: "Find[computer]"}
  - {text: "locate the towel", expect: "Find[towel]"}
  - {text: "I lost my keys", expect: "Find[keys]"}
  - {text: "I can't find my glasses", expect: "Find[glasses]"}
  - {text: "I cannot find the remote control", expect: "Find[remote]"}
  - {text: "have you seen my phone?", expect: "Find[phone]"}
  - {text: "do you know where my medicine is", expect: "Find[medicine]"}
  - {text: "help me find my spectacles", expect: "Find[glasses]"}
  - {text: "show me where the fridge is", expect: "Find[fridge]"}
  - {text: "where is the sofa", expect: "Find[sofa]"}
  - {text: "find some fruit", expect: "Find[fruit]"}
  - {text: "is there any fruit in the kitchen", expect: "Find[fruit]"}
  - {text: "look for the newspaper in the living room", expect: "Find[newspaper]"}
  - {text: "find my phone in the bedroom", expect: "Find[phone]"}
  - {text: "where's the tv remote", expect: "Find[remote]"}
  - {text: "wheres my phone", expect: "Find[phone]"}
  - {text: "my keys are missing, can you look for them", expect: "Find[keys]"}
  - {text: "where is my toothbrush? I looked everywhere", expect: "Find[toothbrush]"}
  - {text: "whre is my lapto", expect: "Find[computer]"}
  - {text: "find the cup, not the book", expect: "Find[cup]"}
  - {text: "go find my glasses", expect: "Find[glasses]"}
  - {text: "track down my phone", expect: "Find[phone]"}
  - {text: "spot the keys for me", expect: "Find[keys]"}
  # --- Swap ----------------------------------------------------------------------------------
  - {text: "swap the apple and the banana", expect: "Swap[apple, banana]"}
  - {text: "swap my cloth with my toothbrush", expect: "Swap[cloth, toothbrush]"}
  - {text: "exchange the book and the newspaper", expect: "Swap[book, newspaper]"}
  - {text: "switch the cup and the phone", expect: "Swap[cup, phone]"}
  - {text: "switch the places of the towel and the blanket", expect: "Swap[towel, blanket]"}
  - {text: "can you swap the remote and my glasses", expect: "Swap[remote, glasses]"}
  - {text: "trade the positions of the keys and the phone", expect: "Swap[keys, phone]"}
  - {text: "put the apple where the orange is and the orange where the apple was",
     expect: "Swap[apple, orange]"}
  - {text: "please swap the towel and the toothbrush", expect: "Swap[towel, toothbrush]"}
  - {text: "swp the book and the cup", expect: "Swap[book, cup]"}
  - {text: "interchange the laptop and the phone", expect: "Swap[computer, phone]"}
  - {text: "swap the mug with the water bottle", expect: "Swap[cup, water_bottle]"}
  # --- statements and cancel -----------------------------------------------------------------
  - {text: "I am in the bedroom", expect: "Statement[bedroom]"}
  - {text: "I'm in the kitchen now", expect: "Statement[kitchen]"}
  - {text: "we are on the balcony", expect: "Statement[balcony]"}
  - {text: "I am at the studio", expect: "Statement[studio]"}
  - {text: "stop", expect: "Cancel"}
  - {text: "cancel that", expect: "Cancel"}
  - {text: "never mind", expect: "Cancel"}
  - {text: "forget it", expect: "Cancel"}
  - {text: "stop, stop!", expect: "Cancel"}
  # --- refusals ------------------------------------------------------------------------------
  - {text: "", expect: "Refusal[empty]"}
  - {text: "   ", expect: "Refusal[empty]"}
  - {text: "?!", expect: "Refusal[empty]"}
  - {text: "asdf qwerty zxcv", expect: "Refusal[not_understood]"}
  - {text: "tell me a joke", expect: "Refusal[outside]"}
  - {text: "play cards with me", expect: "Refusal[outside]"}
  - {text: "what is the weather like today", expect: "Refusal[outside]"}
  - {text: "sing me a song", expect: "Refusal[outside]"}
  - {text: "call my daughter", expect: "Refusal[outside]"}
  - {text: "turn on the lights", expect: "Refusal[outside]"}
  - {text: "what time is it", expect: "Refusal[outside]"}
  - {text: "cook dinner for me", expect: "Refusal[outside]"}
  - {text: "help me take a bath", expect: "Refusal[outside]"}
  - {text: "remind me to take my medicine at noon", expect: "Refusal[outside]"}
  - {text: "how are you", expect: "Refusal[outside]"}
  - {text: "thank you", expect: "Refusal[outside]"}
  - {text: "hello robot", expect: "Refusal[outside]"}
  - {text: "clean the kitchen", expect: "Refusal[outside]"}
  - {text: "read me the newspaper", expect: "Refusal[outside]"}
  - {text: "open the window", expect: "Refusal[outside]"}
  - {text: "clean the bathroom", expect: "Refusal[outside]"}
  - {text: "read me a book", expect: "Refusal[outside]"}
  - {text: "water the plants", expect: "Refusal[outside]"}
  - {text: "turn on the tv", expect: "Refusal[outside]"}
  - {text: "wash the cup", expect: "Refusal[outside]"}
  - {text: "open the fridge", expect: "Refusal[outside]"}
  - {text: "charge my phone", expect: "Refusal[outside]"}
  - {text: "hey", expect: "Refusal[outside]"}
  - {text: "hey robot", expect: "Refusal[outside]"}
  - {text: "please", expect: "Refusal[outside]"}
  - {text: "yes please", expect: "Refusal[outside]"}
  - {text: "good morning", expect: "Refusal[outside]"}
  - {text: "can you hear me", expect: "Refusal[outside]"}
  - {text: "bring me the xylophone", expect: "Refusal[unknown_word]"}
  - {text: "go to the garage", expect: "Refusal[unknown_word]"}
  - {text: "where is my umbrella", expect: "Refusal[unknown_word]"}
  - {text: "bring the bed to the kitchen", expect: "Refusal[immovable]"}
  - {text: "bring me the fridge", expect: "Refusal[immovable]"}
  - {text: "swap the sofa and the tv", expect: "Refusal[immovable]"}
  - {text: "swap the apple", expect: "Refusal[swap_one]"}
  - {text: "swap my cloth", expect: "Refusal[swap_one]"}
  - {text: "bring it to the kitchen", expect: "Refusal[missing]"}
  - {text: "go there", expect: "Refusal[missing]"}
  - {text: "bring me the apple and the banana", expect: "Refusal[ambiguous]"}
  # --- spoken forms: several sentences, fillers, restarts (their punctuation teaches the
  # clause boundary finder, esni_language.clauses, where a transcript's sentences end) ----
  - {text: "I'm cold. Can you bring me my blanket?", expect: "Bring[blanket, user]"}
  - {text: "I want to brush my teeth. Can you bring the toothbrush to the bathroom?",
     expect: "Bring[toothbrush, bathroom]"}
  - {text: "We want to watch the news. Please bring the remote to the lounge.",
     expect: "Bring[remote, living_room]"}
  - {text: "I'd like to have a bath. Could you take my towel to the bathroom?",
     expect: "Bring[towel, bathroom]"}
  - {text: "Um, bring me, uh, the cup.", expect: "Bring[cup, user]"}
  - {text: "Er, could you, like, get me the newspaper?", expect: "Bring[newspaper, user]"}
  - {text: "Bring me the, the orange.", expect: "Bring[orange, user]"}
  - {text: "Not the blanket, the towel. Bring it to me.", expect: "Bring[towel, user]"}
  - {text: "Take the cup to the kitchen, no, the living room.",
     expect: "Bring[cup, living_room]"}
  - {text: "Don't fetch the keys, fetch my phone.", expect: "Bring[phone, user]"}
  - {text: "I don't need the book. I need my glasses.", expect: "Bring[glasses, user]"}
  - {text: "Go to the balcony. Then bring me the newspaper.",
     expect: "Bring[newspaper, user]"}
  # --- indirect phrasings of elderly users (issue 16: generalisation) ------------------------
  - {text: "could you pop the keys in the kitchen for me", expect: "Bring[keys, kitchen]"}
  - {text: "I don't know where I left my phone", expect: "Find[phone]"}
  - {text: "my book is too far away, would you get it for me", expect: "Bring[book, user]"}
  - {text: "can you tell me where my keys are", expect: "Find[keys]"}
  - {text: "go and wait by the bed", expect: "Navigate[bed]"}
  - {text: "find me my phone", expect: "Find[phone]"}
  - {text: "would you be able to get me my book", expect: "Bring[book, user]"}
  - {text: "could I trouble you for a glass of water", expect: "Bring[water_bottle, user]"}
  - {text: "any chance you could get me the remote", expect: "Bring[remote, user]"}
  - {text: "we've run out of water", expect: "Bring[water_bottle, user]"}
  - {text: "I've lost the remote again", expect: "Find[remote]"}
  - {text: "we need to find the remote", expect: "Find[remote]"}
  - {text: "what have I done with the remote", expect: "Find[remote]"}
  - {text: "I had my phone a minute ago", expect: "Find[phone]"}
  - {text: "can you check if my book is in the bedroom", expect: "Find[book]"}
  - {text: "could you see whether the newspaper is on the balcony", expect: "Find[newspaper]"}
  - {text: "make your way to the balcony", expect: "Navigate[balcony]"}
  - {text: "can you make me some toast", expect: "Refusal[outside]"}
  - {text: "could you make me a cup of coffee", expect: "Refusal[outside]"}
  - {text: "would you make me something to eat", expect: "Refusal[outside]"}
  - {text: "can you ring my son", expect: "Refusal[outside]"}
  - {text: "I could do with my glasses", expect: "Bring[glasses, user]"}
  - {text: "I'd appreciate a glass of water", expect: "Bring[water_bottle, user]"}
  - {text: "please call the doctor", expect: "Refusal[outside]"}
  - {text: "phone my daughter for me", expect: "Refusal[outside]"}
  - {text: "help me get dressed", expect: "Refusal[outside]"}
  - {text: "take me out for a walk", expect: "Refusal[outside]"}

heldout:
  # --- Bring ---------------------------------------------------------------------------------
  - {text: "Could you please bring me a banana?", expect: "Bring[banana, user]"}
  - {text: "fetch me the newspaper from the balcony", expect: "Bring[newspaper, user]"}
  - {text: "bring my medicine to the bedroom", expect: "Bring[medicine, bedroom]"}
  - {text: "I want an apple. I am in the living room", expect: "Bring[apple, living_room]"}
  - {text: "I'm in the study; bring me my reading glasses", expect: "Bring[glasses, studio]"}
  - {text: "hey robot, could you possibly get me a cup", expect: "Bring[cup, user]"}
  - {text: "take the book to the lounge", expect: "Bring[book, living_room]"}
  - {text: "carry my phone to the kitchen", expect: "Bring[phone, kitchen]"}
  - {text: "please bring the towels to the washroom", expect: "Bring[towel, bathroom]"}
  - {text: "bring me some fruit", expect: "Bring[fruit, user]"}
  - {text: "get some fruits for the guests on the terrace", expect: "Bring[fruit, balcony]"}
  - {text: "bring the blanket from the bedroom to the living room", expect: "Bring[blanket, living_room]"}
  - {text: "I need my tablets", expect: "Bring[medicine, user]"}
  - {text: "can you grab my keys", expect: "Bring[keys, user]"}
  - {text: "bring me the remote, not the phone", expect: "Bring[remote, user]"}
  - {text: "don't bring the book, bring the newspaper", expect: "Bring[newspaper, user]"}
  - {text: "bring the orange to the studio, no, to the kitchen", expect: "Bring[orange, kitchen]"}
  - {text: "Bring Me The Laptop", expect: "Bring[computer, user]"}
  - {text: "bring the cup to the kitchn", expect: "Bring[cup, kitchen]"}
  - {text: "brign the towl to the bathroom", expect: "Bring[towel, bathroom]"}
  - {text: "fetch my mobile phone", expect: "Bring[phone, user]"}
  - {text: "I'd like something to drink", expect: "Bring[drink, user]"}
  - {text: "move the water bottle to the studio", expect: "Bring[water_bottle, studio]"}
  - {text: "give me my pills please", expect: "Bring[medicine, user]"}
  - {text: "hand me my spectacles", expect: "Bring[glasses, user]"}
  - {text: "I am on the balcony. Please bring me the newspaper.", expect: "Bring[newspaper, balcony]"}
  - {text: "please take the clothes to the bedroom", expect: "Bring[cloth, bedroom]"}
  - {text: "could you carry the mug to the living-room", expect: "Bring[cup, living_room]"}
  - {text: "bring the apple here", expect: "Bring[apple, user]"}
  - {text: "get the remote off the sofa", expect: "Bring[remote, user]"}
  - {text: "there are visitors in the lounge, bring them something to eat", expect: "Bring[fruit, living_room]"}
  - {text: "bring my toothbrush to the bathroom please", expect: "Bring[toothbrush, bathroom]"}
  # --- Navigate ------------------------------------------------------------------------------
  - {text: "go to the balcony", expect: "Navigate[balcony]"}
  - {text: "please go to the living room", expect: "Navigate[living_room]"}
  - {text: "could you come to the kitchen", expect: "Navigate[kitchen]"}
  - {text: "come to the studio please", expect: "Navigate[studio]"}
  - {text: "navigate to the washroom", expect: "Navigate[bathroom]"}
  - {text: "come over here", expect: "Navigate[user]"}
  - {text: "I'm in the bathroom, come to me", expect: "Navigate[bathroom]"}
  - {text: "can you come here please", expect: "Navigate[user]"}
  - {text: "head over to the terrace", expect: "Navigate[balcony]"}
  - {text: "go to the bedrom", expect: "Navigate[bedroom]"}
  - {text: "move to the study", expect: "Navigate[studio]"}
  - {text: "not the balcony, go to the kitchen", expect: "Navigate[kitchen]"}
  - {text: "go to the bathroom. Actually, go to the bedroom instead", expect: "Navigate[bedroom]"}
  - {text: "Hey robot, come to my bedroom", expect: "Navigate[bedroom]"}
  - {text: "go to the desk", expect: "Navigate[desk]"}
  - {text: "take me to the kitchen please", expect: "Navigate[kitchen]"}
  - {text: "GO TO THE LOUNGE", expect: "Navigate[living_room]"}
  - {text: "I need you in the studio", expect: "Navigate[studio]"}
  # --- Find ----------------------------------------------------------------------------------
  - {text: "where is my laptop", expect: "Find[computer]"}
  - {text: "where are my glasses", expect: "Find[glasses]"}
  - {text: "can you find the remote control", expect: "Find[remote]"}
  - {text: "please find my medicine", expect: "Find[medicine]"}
  - {text: "look for my keys", expect: "Find[keys]"}
  - {text: "I can't find my phone anywhere", expect: "Find[phone]"}
  - {text: "Where did I put the book?", expect: "Find[book]"}
  - {text: "have you seen my glasses", expect: "Find[glasses]"}
  - {text: "search for my toothbrush", expect: "Find[toothbrush]"}
  - {text: "where is the newspaper? I can't find it", expect: "Find[newspaper]"}
  - {text: "find my keyes", expect: "Find[keys]"}
  - {text: "help me find the towel", expect: "Find[towel]"}
  - {text: "locate my phone in the studio", expect: "Find[phone]"}
  - {text: "where is the fridge", expect: "Find[fridge]"}
  # --- Swap ----------------------------------------------------------------------------------
  - {text: "swap the book and the newspaper", expect: "Swap[book, newspaper]"}
  - {text: "can you swap my towel and my toothbrush", expect: "Swap[towel, toothbrush]"}
  - {text: "exchange the apple with the orange", expect: "Swap[apple, orange]"}
  - {text: "switch the phone and the remote", expect: "Swap[phone, remote]"}
  - {text: "please swap the cups and the glasses", expect: "Swap[cup, glasses]"}
  - {text: "swap the clothes and the blanket", expect: "Swap[cloth, blanket]"}
  # --- statements and cancel -----------------------------------------------------------------
  - {text: "I am in the living room", expect: "Statement[living_room]"}
  - {text: "I'm at the bedroom", expect: "Statement[bedroom]"}
  - {text: "cancel", expect: "Cancel"}
  - {text: "stop that", expect: "Cancel"}
  - {text: "oh never mind", expect: "Cancel"}
  # --- refusals ------------------------------------------------------------------------------
  - {text: "", expect: "Refusal[empty]"}
  - {text: "blorp fnord", expect: "Refusal[not_understood]"}
  - {text: "tell me a story", expect: "Refusal[outside]"}
  - {text: "play chess with me", expect: "Refusal[outside]"}
  - {text: "what is the weather", expect: "Refusal[outside]"}
  - {text: "sing a song for me", expect: "Refusal[outside]"}
  - {text: "bring me the piano", expect: "Refusal[unknown_word]"}
  - {text: "go to the attic", expect: "Refusal[unknown_word]"}
  - {text: "bring me the sofa", expect: "Refusal[immovable]"}
  - {text: "swap the bed and the wardrobe", expect: "Refusal[immovable]"}
  - {text: "swap the book", expect: "Refusal[swap_one]"}
  # --- written after the parser was tuned, scored once before any change (39/40) -------
  - {text: "would you be so kind as to bring me the newspaper", expect: "Bring[newspaper, user]"}
  - {text: "I'd like my glasses please", expect: "Bring[glasses, user]"}
  - {text: "can you bring a cup to the living room", expect: "Bring[cup, living_room]"}
  - {text: "robot please fetch my toothbrush from the bathroom", expect: "Bring[toothbrush, user]"}
  - {text: "bring the keys to the kitchen please", expect: "Bring[keys, kitchen]"}
  - {text: "my phone is in the bedroom, bring it to me", expect: "Bring[phone, user]"}
  - {text: "I'm in the lounge. Can you get me a banana?", expect: "Bring[banana, living_room]"}
  - {text: "take these towels to the balcony", expect: "Bring[towel, balcony]"}
  - {text: "bring me an orange, not an apple", expect: "Bring[orange, user]"}
  - {text: "please carry my laptop into the office", expect: "Bring[computer, studio]"}
  - {text: "I need something to drink", expect: "Bring[drink, user]"}
  - {text: "get the blanket for me", expect: "Bring[blanket, user]"}
  - {text: "brng my medcine", expect: "Bring[medicine, user]"}
  - {text: "go into the kitchen", expect: "Navigate[kitchen]"}
  - {text: "please move to the bedroom", expect: "Navigate[bedroom]"}
  - {text: "come to the balcony please", expect: "Navigate[balcony]"}
  - {text: "robot, come here please", expect: "Navigate[user]"}
  - {text: "I'm in the studio, please come", expect: "Navigate[studio]"}
  - {text: "go to the veranda", expect: "Navigate[balcony]"}
  - {text: "can you go to the sitting room", expect: "Navigate[living_room]"}
  - {text: "drive over to the wardrobe", expect: "Navigate[wardrobe]"}
  - {text: "no, not the bathroom, the kitchen", expect: "Navigate[kitchen]"}
  - {text: "where did my keys go", expect: "Find[keys]"}
  - {text: "do you know where the remote is", expect: "Find[remote]"}
  - {text: "find the book please", expect: "Find[book]"}
  - {text: "I can't see my glasses anywhere", expect: "Find[glasses]"}
  - {text: "where's my mobile", expect: "Find[phone]"}
  - {text: "look for some fruit", expect: "Find[fruit]"}
  - {text: "search the house for my phone", expect: "Find[phone]"}
  - {text: "swap the cup with the book", expect: "Swap[cup, book]"}
  - {text: "could you switch my towel and my clothes", expect: "Swap[towel, cloth]"}
  - {text: "exchange the newspaper and the remote please", expect: "Swap[newspaper, remote]"}
  - {text: "I am sitting in the living room", expect: "Statement[living_room]"}
  - {text: "we're in the bedroom", expect: "Statement[bedroom]"}
  - {text: "cancel it", expect: "Cancel"}
  - {text: "stop please", expect: "Cancel"}
  - {text: "what's your name", expect: "Refusal[outside]"}
  - {text: "play some music", expect: "Refusal[outside]"}
  - {text: "bring me the dog", expect: "Refusal[unknown_word]"}
  - {text: "move the wardrobe to the studio", expect: "Refusal[immovable]"}

templates:
  - "bring me the {object}"
  - "bring me a {object}"
  - "bring me my {object}"
  - "please bring the {object} to the {place}"
  - "can you bring me the {object}"
  - "could you bring my {object} to the {place}"
  - "fetch my {object}"
  - "get me the {object}"
  - "take the {object} to the {place}"
  - "carry the {object} to the {place}"
  - "bring the {object} from the {place} to the {place}"
  - "i want a {object}"
  - "i need my {object}"
  - "bring me some {category}"
  - "bring some {category} to the {place}"
  - "go to the {place}"
  - "please go to the {place}"
  - "can you come to the {place}"
  - "come to my {place}"
  - "navigate to the {place}"
  - "come here"
  - "come to me"
  - "where is my {object}"
  - "where are my {object}"
  - "where is the {object}"
  - "find my {object}"
  - "can you find the {object}"
  - "i can't find my {object}"
  - "look for my {object}"
  - "swap the {object} and the {object}"
  - "can you swap my {object} and my {object}"
  - "swap my {object} with my {object}"
  - "i am in the {place}"
  - "i am at the {place}"
  - "stop"
  - "cancel"
  - "never mind"
