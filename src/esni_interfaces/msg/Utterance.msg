# What the speech node heard in one utterance, for the commander to act on or to confirm.

std_msgs/Header header
string text            # the chosen transcript, lower case (after n-best rescoring)
float32 confidence     # how sure the hearing is of what the text means, 0 to 1
string[] alternatives  # the recogniser's n-best transcripts, best first (text may be one)
string source          # where the audio came from: the WAV path, or the stream and what ended
                       # the utterance ("esni/audio (ended by silence)", "microphone (...)")
