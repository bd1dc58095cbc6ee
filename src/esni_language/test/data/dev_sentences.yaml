# Development sentences for generalisation (issue 16): written the way elderly and disabled
# people talk to a helper robot, to find and fix what the parser misses. They are NOT the
# blind set (src/esni_eval), which was never looked at while these were written or fixed.
# Same {text, expect} format and grammar as esni_language/data/commands.yaml; nothing
# trains on them (test/test_dev_sentences.py scores them, typed and as transcripts).

dev:
  # --- Bring: polite, indirect, several sentences ------------------------------------------
  - {text: "Would you be a dear and bring me my specs?", expect: "Bring[glasses, user]"}
  - {text: "Be a love and fetch my cardigan, I'm freezing.", expect: "Refusal[unknown_word]"}
  - {text: "I can't reach my tablets. Could you bring them over?",
     expect: "Bring[medicine, user]"}
  - {text: "It's time for my pills, would you get them for me", expect: "Bring[medicine, user]"}
  - {text: "My eyes are tired. Could I have my reading glasses, please?",
     expect: "Bring[glasses, user]"}
  - {text: "I'd be ever so grateful if you could bring me the telly remote",
     expect: "Bring[remote, user]"}
  - {text: "Where's my mobile got to? Bring it here, would you.", expect: "Bring[phone, user]"}
  - {text: "I'm parched, a bottle of water would be lovely", expect: "Bring[water_bottle, user]"}
  - {text: "Could you do me a favour and fetch the newspaper?",
     expect: "Bring[newspaper, user]"}
  - {text: "I fancy a banana, dear", expect: "Bring[banana, user]"}
  - {text: "Do you think you could get me my blanket? My legs are cold.",
     expect: "Bring[blanket, user]"}
  - {text: "Is it possible to bring the mug into the kitchen?", expect: "Bring[cup, kitchen]"}
  - {text: "Would you kindly take my laptop to the study", expect: "Bring[computer, studio]"}
  - {text: "I would really appreciate it if you brought me an apple",
     expect: "Bring[apple, user]"}
  - {text: "The phone is ringing, bring me the phone quickly", expect: "Bring[phone, user]"}
  - {text: "Can you pop the towel in the bathroom for me", expect: "Bring[towel, bathroom]"}
  - {text: "Please take the cup back to the kitchen when you can",
     expect: "Bring[cup, kitchen]"}
  - {text: "I left my book in the bedroom. Could you bring it to me?",
     expect: "Bring[book, user]"}
  - {text: "I'm in the lounge and I need my medication", expect: "Bring[medicine, living_room]"}
  - {text: "I'm sitting in the front room, could you fetch my glasses",
     expect: "Bring[glasses, living_room]"}
  - {text: "I'm lying on the couch, bring me the clicker",
     expect: "Bring[remote, living_room]"}
  - {text: "Fetch me my cellphone please", expect: "Bring[phone, user]"}
  - {text: "I need my meds, they're in the kitchen", expect: "Bring[medicine, user]"}
  # --- Bring: objects and rooms by description -------------------------------------------
  - {text: "Bring me the thing I read with", expect: "Bring[glasses, user]"}
  - {text: "Could you get me something to read", expect: "Bring[reading, user]"}
  - {text: "Take the towel to the room where I cook", expect: "Bring[towel, kitchen]"}
  - {text: "Bring the book to the room where I sleep", expect: "Bring[book, bedroom]"}
  - {text: "Bring my toothbrush to the room where I wash", expect: "Bring[toothbrush, bathroom]"}
  - {text: "Can you bring me something for my headache", expect: "Bring[medicine, user]"}
  - {text: "Bring me the thing for the telly", expect: "Bring[remote, user]"}
  # --- Bring: corrections ------------------------------------------------------------------
  - {text: "No, not the apple, the banana", expect: "Bring[banana, user]"}
  - {text: "Bring me the apple. Oh no, sorry, I meant the orange.",
     expect: "Bring[orange, user]"}
  - {text: "Fetch my keys, I mean my phone", expect: "Bring[phone, user]"}
  - {text: "Take the blanket to the bedroom. No wait, the lounge.",
     expect: "Bring[blanket, living_room]"}
  - {text: "Bring me the cup, not the glasses, the cup", expect: "Bring[cup, user]"}
  # --- Bring: transcripts with fillers and restarts -----------------------------------------
  - {text: "um could you uh bring me my my glasses", expect: "Bring[glasses, user]"}
  - {text: "er bring the the remote to the lounge please", expect: "Bring[remote, living_room]"}
  - {text: "hmm I need er my tablets", expect: "Bring[medicine, user]"}
  - {text: "so um can you get me a a drink of water", expect: "Bring[water_bottle, user]"}
  - {text: "well er bring me an orange you know", expect: "Bring[orange, user]"}
  # --- Find -------------------------------------------------------------------------------
  - {text: "I've lost my specs again, can you find them?", expect: "Find[glasses]"}
  - {text: "Have you seen my mobile anywhere?", expect: "Find[phone]"}
  - {text: "I don't know where I put my keys", expect: "Find[keys]"}
  - {text: "Can you have a look for the remote", expect: "Find[remote]"}
  - {text: "My glasses have gone missing", expect: "Find[glasses]"}
  - {text: "I can't remember where my tablets are", expect: "Find[medicine]"}
  - {text: "Could you help me look for my book", expect: "Find[book]"}
  - {text: "Any idea where the newspaper is?", expect: "Find[newspaper]"}
  - {text: "um where have I put my phone", expect: "Find[phone]"}
  - {text: "I wonder where my towel is", expect: "Find[towel]"}
  - {text: "See if you can find the clicker", expect: "Find[remote]"}
  # --- Navigate ---------------------------------------------------------------------------
  - {text: "Would you come into the kitchen please", expect: "Navigate[kitchen]"}
  - {text: "Come and see me in the lounge", expect: "Navigate[living_room]"}
  - {text: "Could you come here a moment, dear", expect: "Navigate[user]"}
  - {text: "Please pop into the bedroom", expect: "Navigate[bedroom]"}
  - {text: "Go to the room where I cook", expect: "Navigate[kitchen]"}
  - {text: "I'd like you to go to the bathroom", expect: "Navigate[bathroom]"}
  - {text: "Can you go and wait in the hallway", expect: "Refusal[unknown_word]"}
  - {text: "uh go to the er the study", expect: "Navigate[studio]"}
  - {text: "I need you over here", expect: "Navigate[user]"}
  - {text: "Come to the front room", expect: "Navigate[living_room]"}
  # --- Statement --------------------------------------------------------------------------
  - {text: "I'm sitting in the lounge", expect: "Statement[living_room]"}
  - {text: "I'm in the kitchen at the moment", expect: "Statement[kitchen]"}
  - {text: "I'm out on the patio", expect: "Statement[balcony]"}
  - {text: "We're sitting in the front room", expect: "Statement[living_room]"}
  - {text: "I'm just in the bathroom", expect: "Statement[bathroom]"}
  - {text: "I am now in the study", expect: "Statement[studio]"}
  - {text: "I'm lying in bed", expect: "Statement[bedroom]"}
  - {text: "um I'm in the er bedroom", expect: "Statement[bedroom]"}
  - {text: "Just so you know, I'm in the kitchen", expect: "Statement[kitchen]"}
  # --- Cancel -----------------------------------------------------------------------------
  - {text: "Never mind, dear", expect: "Cancel"}
  - {text: "Oh, forget about it", expect: "Cancel"}
  - {text: "Don't bother", expect: "Cancel"}
  - {text: "No, don't do that", expect: "Cancel"}
  - {text: "Stop what you're doing", expect: "Cancel"}
  - {text: "That's alright, leave it", expect: "Cancel"}
  - {text: "I've changed my mind", expect: "Cancel"}
  - {text: "No need, thank you", expect: "Cancel"}
  - {text: "Please stop", expect: "Cancel"}
  - {text: "um never mind that", expect: "Cancel"}
  - {text: "Scratch that", expect: "Cancel"}
  # --- Swap -------------------------------------------------------------------------------
  - {text: "Could you swap round the cup and the book", expect: "Swap[cup, book]"}
  - {text: "Swap over my specs and the telly remote", expect: "Swap[glasses, remote]"}
  # --- Refusals ---------------------------------------------------------------------------
  - {text: "Could you make me a cup of tea", expect: "Refusal[outside]"}
  - {text: "Help me get out of bed", expect: "Refusal[outside]"}
  - {text: "Would you call my son for me", expect: "Refusal[outside]"}
  - {text: "Bring me the cat", expect: "Refusal[unknown_word]"}
  - {text: "Fetch the sofa for me", expect: "Refusal[immovable]"}
  # --- second batch, written after the first fixes ----------------------------------------
  - {text: "I haven't got my glasses, could you find them and bring them to me",
     expect: "Bring[glasses, user]"}
  - {text: "My throat is dry, I could do with some water", expect: "Bring[water_bottle, user]"}
  - {text: "I'm peckish, have we got any fruit", expect: "Bring[fruit, user]"}
  - {text: "Can I have my phone back", expect: "Bring[phone, user]"}
  - {text: "Can you tell me where the tablets are", expect: "Find[medicine]"}
  - {text: "Where on earth are my keys", expect: "Find[keys]"}
  - {text: "I've gone into the kitchen", expect: "Statement[kitchen]"}
  - {text: "Hold on, stop", expect: "Cancel"}
  - {text: "Actually, don't worry about it", expect: "Cancel"}
  - {text: "It doesn't matter", expect: "Cancel"}
  - {text: "Come through to the kitchen", expect: "Navigate[kitchen]"}
  - {text: "Go and wait by the sofa", expect: "Navigate[sofa]"}
  # --- third batch ------------------------------------------------------------------------
  - {text: "I'm having a rest in the bedroom", expect: "Statement[bedroom]"}
  - {text: "I'm on the sofa", expect: "Statement[living_room]"}
  - {text: "It's me, I'm in the bathroom", expect: "Statement[bathroom]"}
  - {text: "I don't need it any more", expect: "Cancel"}
  - {text: "Forget what I said", expect: "Cancel"}
  - {text: "Ignore that", expect: "Cancel"}
  - {text: "Enough, thank you", expect: "Cancel"}
  - {text: "Please don't", expect: "Cancel"}
  - {text: "Could you wander over to the kitchen", expect: "Navigate[kitchen]"}
  - {text: "Can you get yourself to the bathroom", expect: "Navigate[bathroom]"}
  # --- fourth batch: Find vs Bring, indirect requests, descriptions, several sentences ---
  - {text: "Have you seen my glasses anywhere, dear?", expect: "Find[glasses]"}
  - {text: "Do you know where I put the remote?", expect: "Find[remote]"}
  - {text: "Could you look for my keys? I think I dropped them.", expect: "Find[keys]"}
  - {text: "Where have my tablets gone?", expect: "Find[medicine]"}
  - {text: "I can't see my phone anywhere", expect: "Find[phone]"}
  - {text: "Would you be able to find my book for me?", expect: "Find[book]"}
  - {text: "I've mislaid my specs", expect: "Find[glasses]"}
  - {text: "Look around for my mobile please", expect: "Find[phone]"}
  - {text: "Is my laptop in the study?", expect: "Find[computer]"}
  - {text: "Try to find the telly remote, it's somewhere in the lounge", expect: "Find[remote]"}
  - {text: "My keys have disappeared, could you search for them?", expect: "Find[keys]"}
  - {text: "Find my glasses and bring them to me", expect: "Bring[glasses, user]"}
  - {text: "um I've lost the er the clicker", expect: "Find[remote]"}
  - {text: "I could do with my blanket, it's chilly", expect: "Bring[blanket, user]"}
  - {text: "Would you mind fetching my glasses", expect: "Bring[glasses, user]"}
  - {text: "Would you mind getting me a drink of water?", expect: "Bring[water_bottle, user]"}
  - {text: "I wouldn't mind an orange", expect: "Bring[orange, user]"}
  - {text: "If it's not too much trouble, I'd like the newspaper",
     expect: "Bring[newspaper, user]"}
  - {text: "Any chance of a banana?", expect: "Bring[banana, user]"}
  - {text: "I'm dying for a drink", expect: "Bring[drink, user]"}
  - {text: "Could I trouble you for my pills", expect: "Bring[medicine, user]"}
  - {text: "Be an angel and get me the paper", expect: "Bring[newspaper, user]"}
  - {text: "It would be nice to have my book", expect: "Bring[book, user]"}
  - {text: "Pet, could you bring us a cup", expect: "Bring[cup, user]"}
  - {text: "Be a good lad and bring me the paper from the porch",
     expect: "Bring[newspaper, user]"}
  - {text: "Could you fetch me something to keep me warm", expect: "Bring[blanket, user]"}
  - {text: "Bring the thing I brush my teeth with to the bathroom",
     expect: "Bring[toothbrush, bathroom]"}
  - {text: "I need something to dry myself with", expect: "Bring[towel, user]"}
  - {text: "Fetch me a bit of fruit", expect: "Bring[fruit, user]"}
  - {text: "Please take the blanket to the spare room", expect: "Bring[blanket, bedroom]"}
  - {text: "Bring my book to the sitting room", expect: "Bring[book, living_room]"}
  - {text: "Can you go to the loo", expect: "Navigate[bathroom]"}
  - {text: "Pop the newspaper on the veranda", expect: "Bring[newspaper, balcony]"}
  - {text: "Nip into the kitchen for me", expect: "Navigate[kitchen]"}
  - {text: "Take the book to the 2nd bedroom", expect: "Bring[book, bedroom_2]"}
  - {text: "I'm in the bedroom. I'd like my glasses please.", expect: "Bring[glasses, bedroom]"}
  - {text: "I'm sat in the lounge. Could you find the remote?", expect: "Find[remote]"}
  - {text: "I'm in the kitchen. Bring me my phone, it's in the bedroom.",
     expect: "Bring[phone, kitchen]"}
  - {text: "We're out on the terrace and we'd love some fruit", expect: "Bring[fruit, balcony]"}
  - {text: "I'm in bed. Please come here.", expect: "Navigate[bedroom]"}
  - {text: "I'm in the bathroom and I've run out of towels", expect: "Bring[towel, bathroom]"}
  - {text: "Bring me the book, no sorry, the newspaper", expect: "Bring[newspaper, user]"}
  - {text: "Take the cup to the lounge. Actually, take it to the kitchen.",
     expect: "Bring[cup, kitchen]"}
  - {text: "Find my keys. Oh wait, I mean my glasses.", expect: "Find[glasses]"}
  - {text: "Go to the kitchen, sorry, I meant the bedroom", expect: "Navigate[bedroom]"}
  - {text: "Not the blanket, I want the towel", expect: "Bring[towel, user]"}
  - {text: "Don't go to the kitchen, come to me", expect: "Navigate[user]"}
  - {text: "I don't want an apple, get me a banana instead", expect: "Bring[banana, user]"}
  - {text: "Don't bring anything, just find my phone", expect: "Find[phone]"}
  - {text: "Change round the apple and the orange", expect: "Swap[apple, orange]"}
  - {text: "Could you make me a sandwich", expect: "Refusal[outside]"}
  - {text: "Bring me my walking stick", expect: "Refusal[unknown_word]"}
  - {text: "Please carry the wardrobe into the bedroom", expect: "Refusal[immovable]"}
  - {text: "Go to the garden", expect: "Refusal[unknown_word]"}
  - {text: "Open the front door for me", expect: "Refusal[outside]"}
  - {text: "Bring the television over here", expect: "Refusal[immovable]"}
  - {text: "Dear, would you fetch my slippers", expect: "Refusal[unknown_word]"}
  - {text: "Can you take me for a walk", expect: "Refusal[outside]"}
  - {text: "I need to find my glasses", expect: "Find[glasses]"}
  - {text: "I'd like you to find my phone", expect: "Find[phone]"}
  - {text: "I want to know where my keys are", expect: "Find[keys]"}
  - {text: "Go and look for my book in the bedroom", expect: "Find[book]"}
  - {text: "Could you check whether my phone is in the kitchen", expect: "Find[phone]"}
  - {text: "My glasses, please", expect: "Bring[glasses, user]"}
  - {text: "A glass of water please, love", expect: "Bring[water_bottle, user]"}
  - {text: "Could I get my pills", expect: "Bring[medicine, user]"}
  - {text: "Would it be possible to have an apple", expect: "Bring[apple, user]"}
  - {text: "I'm after the newspaper", expect: "Bring[newspaper, user]"}
  # --- fifth batch: harder Find vs Bring, refused Bring, written after the fourth's fixes --
  - {text: "Could you have a look and see where my phone is?", expect: "Find[phone]"}
  - {text: "I've been looking for my keys all morning", expect: "Find[keys]"}
  - {text: "Do you happen to know where the remote has got to?", expect: "Find[remote]"}
  - {text: "Where did I put my tablets, dear?", expect: "Find[medicine]"}
  - {text: "I want to know where my book is", expect: "Find[book]"}
  - {text: "I'm looking for my specs", expect: "Find[glasses]"}
  - {text: "Can you find out where my mobile is", expect: "Find[phone]"}
  - {text: "Would you go and look for the newspaper", expect: "Find[newspaper]"}
  - {text: "Please help me find my walking frame", expect: "Refusal[unknown_word]"}
  - {text: "Search the bedroom for my glasses", expect: "Find[glasses]"}
  - {text: "Is the remote in the lounge?", expect: "Find[remote]"}
  - {text: "I think I left my phone somewhere in the kitchen, can you find it?",
     expect: "Find[phone]"}
  - {text: "I'd love a cuppa", expect: "Bring[cup, user]"}
  - {text: "Oh, my back is killing me, I need my painkillers", expect: "Bring[medicine, user]"}
  - {text: "I'm so cold, could you get my blanket from the bedroom",
     expect: "Bring[blanket, user]"}
  - {text: "Could you be so kind as to fetch my book", expect: "Bring[book, user]"}
  - {text: "I'd appreciate my newspaper", expect: "Bring[newspaper, user]"}
  - {text: "I'm sitting in the armchair, could I have the remote", expect: "Bring[remote, user]"}
  - {text: "Can you bring my tablets through to the lounge",
     expect: "Bring[medicine, living_room]"}
  - {text: "My phone is in the bedroom, can you get it for me", expect: "Bring[phone, user]"}
  - {text: "I'm after a drink, love", expect: "Bring[drink, user]"}
  - {text: "Hand me my glasses, would you", expect: "Bring[glasses, user]"}
  - {text: "Get us a banana, pet", expect: "Bring[banana, user]"}
  - {text: "Could you carry my cup to the kitchen for me", expect: "Bring[cup, kitchen]"}
  - {text: "I'm in the study. My laptop is in the bedroom. Bring it here please.",
     expect: "Bring[computer, studio]"}
  - {text: "Bring the bed over here", expect: "Refusal[immovable]"}
  - {text: "Move the fridge into the lounge", expect: "Refusal[immovable]"}
  - {text: "Fetch me a beer from the fridge", expect: "Refusal[unknown_word]"}
  - {text: "Go to the cellar", expect: "Refusal[unknown_word]"}
  - {text: "Can you do the washing up", expect: "Refusal[outside]"}
  - {text: "Please put the kettle on", expect: "Refusal[outside]"}
  - {text: "Bring me the remote. No, not the remote, my glasses.", expect: "Bring[glasses, user]"}
  - {text: "Go to the bedroom, no wait, the bathroom", expect: "Navigate[bathroom]"}
  - {text: "Not my book, my newspaper please", expect: "Bring[newspaper, user]"}
  - {text: "I don't need the blanket any more, but could you bring me a cup",
     expect: "Bring[cup, user]"}
  - {text: "Could you swap the book on my desk with the newspaper",
     expect: "Swap[book, newspaper]"}
  - {text: "go to the second bathroom please", expect: "Navigate[bathroom_2]"}
  # --- sixth batch: written before running them (statements with other words around them,
  # elderly phrasing, indirect Navigate, Find vs Bring, unusual Swap, refusals) -------------
  - {text: "Hello dear, it's only me, I'm in the kitchen now", expect: "Statement[kitchen]"}
  - {text: "I've just sat down in the lounge", expect: "Statement[living_room]"}
  - {text: "I'm having my bath, so I'm in the bathroom if you need me",
     expect: "Statement[bathroom]"}
  - {text: "I'll be in the bedroom having a lie down", expect: "Statement[bedroom]"}
  - {text: "Just to let you know I'm out on the balcony", expect: "Statement[balcony]"}
  - {text: "I'm upstairs in the bedroom now, love", expect: "Statement[bedroom]"}
  - {text: "I've come through to the study", expect: "Statement[studio]"}
  - {text: "Right, I'm sat in the kitchen", expect: "Statement[kitchen]"}
  - {text: "Would you mind coming to the bedroom", expect: "Navigate[bedroom]"}
  - {text: "I need you in the kitchen, please", expect: "Navigate[kitchen]"}
  - {text: "Can you make your way to the bathroom", expect: "Navigate[bathroom]"}
  - {text: "Why don't you go and wait in the study", expect: "Navigate[studio]"}
  - {text: "Come over here, will you", expect: "Navigate[user]"}
  - {text: "I'd like you to go out onto the balcony", expect: "Navigate[balcony]"}
  - {text: "Off you go to the kitchen", expect: "Navigate[kitchen]"}
  - {text: "It's lonely in here. Come to the lounge and keep me company.",
     expect: "Navigate[living_room]"}
  - {text: "Could you tell me where my glasses are?", expect: "Find[glasses]"}
  - {text: "I can't find the remote anywhere", expect: "Find[remote]"}
  - {text: "Do you know where I left my keys?", expect: "Find[keys]"}
  - {text: "My phone has disappeared again", expect: "Find[phone]"}
  - {text: "Have a look round for my book, would you", expect: "Find[book]"}
  - {text: "I'm not sure where the newspaper went", expect: "Find[newspaper]"}
  - {text: "I had my book a minute ago. Now I can't find it.", expect: "Find[book]"}
  - {text: "Could you fetch my glasses from wherever I left them",
     expect: "Bring[glasses, user]"}
  - {text: "Find my phone and bring it to me", expect: "Bring[phone, user]"}
  - {text: "Oh dear, I've dropped my glasses and I can't bend down. Could you pick them up for
       me?", expect: "Bring[glasses, user]"}
  - {text: "I'm a bit thirsty. Could I trouble you for a glass of water?",
     expect: "Bring[water_bottle, user]"}
  - {text: "When you get a minute, would you bring me the paper",
     expect: "Bring[newspaper, user]"}
  - {text: "I'm in the bedroom and I'm cold. Bring me the blanket, please.",
     expect: "Bring[blanket, bedroom]"}
  - {text: "My hands are wet, pass me a towel", expect: "Bring[towel, user]"}
  - {text: "I've finished with this cup, take it to the kitchen", expect: "Bring[cup, kitchen]"}
  - {text: "Could you put my book back in the study", expect: "Bring[book, studio]"}
  - {text: "Pop the blanket on the sofa in the lounge", expect: "Bring[blanket, living_room]"}
  - {text: "I'm feeling a bit peckish, could you get me an apple", expect: "Bring[apple, user]"}
  - {text: "Put the cup where the book is and the book where the cup is",
     expect: "Swap[cup, book]"}
  - {text: "Could you switch the places of my keys and my phone", expect: "Swap[keys, phone]"}
  - {text: "Can you make the towel and the blanket change places",
     expect: "Swap[towel, blanket]"}
  - {text: "Would you be able to run me a bath", expect: "Refusal[outside]"}
  - {text: "Help me up the stairs, please", expect: "Refusal[outside]"}
  - {text: "Turn the heating up a bit, would you", expect: "Refusal[outside]"}
  - {text: "Call my daughter for me", expect: "Refusal[outside]"}
  - {text: "Fetch my handbag from the bedroom", expect: "Refusal[unknown_word]"}
  - {text: "Carry the sofa out to the balcony", expect: "Refusal[immovable]"}
  - {text: "Oh, hang on, don't bother with that", expect: "Cancel"}
