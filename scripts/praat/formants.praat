# formants.praat: F1, F2, F3 and F0 of a steady stretch of a WAV file, by Praat's own analyses.
#
# Run through scripts/praat-formants.sh, which fills every argument (Praat's --run takes the
# form's fields in order and all of them):
#   praat --no-pref-files --run formants.praat FILE START_S END_S CEILING_HZ MAX_BANDWIDTH_HZ
#
#   FILE              absolute path of the WAV file (Praat resolves a relative one against the
#                     script's folder); only its first channel is read
#   START_S, END_S    the stretch analysed, s; END_S <= START_S: the middle half of the span from
#                     the first to the last voiced pitch frame (leading and trailing silence or
#                     noise left out)
#   CEILING_HZ        the Burg formant ceiling (5000 for an adult male voice, 5500 female)
#   MAX_BANDWIDTH_HZ  in each frame, formant candidates wider than this are passed over before
#                     the frame's formants are numbered F1, F2, F3 (a broad pole of the spectral
#                     tilt is then not taken for F1); 0 keeps every candidate
#
# Methods (Praat's manual, "Sound: To Formant (burg)...", "Sound: To Pitch (ac)..."): Burg LPC,
# five formants below the ceiling, 25 ms Gaussian windows, pre-emphasis from 50 Hz; pitch by
# Boersma's (1993) autocorrelation method, 75-600 Hz, Praat's standard costs and thresholds.
#
# Prints one line: "F1=<Hz> F2=<Hz> F3=<Hz> F0=<Hz> start=<s> end=<s>"; F1-F3 are the medians over
# the frames in the stretch that have that many formants, F0 is the mean over its voiced frames;
# "nan" where a value is undefined (no frame, no voicing).

form Formants and F0 of a stretch
	sentence File
	real Start_s 0
	real End_s 0
	positive Ceiling_hz 5000
	real Max_bandwidth_hz 600
endform

procedure text: .value, .decimals
	if .value = undefined
		.s$ = "nan"
	else
		.s$ = fixed$ (.value, .decimals)
	endif
endproc

# The median of .values#, undefined when it is empty.
procedure median: .values#
	.n = size (.values#)
	if .n = 0
		.value = undefined
	else
		.sorted# = sort# (.values#)
		.half = (.n + 1) / 2
		.value = (.sorted# [floor (.half)] + .sorted# [ceiling (.half)]) / 2
	endif
endproc

wav = Read from file: file$
channels = Get number of channels
if channels > 1
	first_channel = Extract one channel: 1
	removeObject: wav
	wav = first_channel
endif
file_start = Get start time
file_end = Get end time

selectObject: wav
pitch = To Pitch (ac): 0, 75, 15, "no", 0.03, 0.45, 0.01, 0.35, 0.14, 600

start = start_s
end = end_s
if end <= start
	span_start = file_start
	span_end = file_end
	selectObject: pitch
	frames = Get number of frames
	first_voiced = 0
	last_voiced = 0
	for frame from 1 to frames
		f0_hz = Get value in frame: frame, "Hertz"
		if f0_hz <> undefined
			if first_voiced = 0
				first_voiced = frame
			endif
			last_voiced = frame
		endif
	endfor
	if last_voiced > first_voiced
		span_start = Get time from frame number: first_voiced
		span_end = Get time from frame number: last_voiced
	endif
	start = span_start + (span_end - span_start) / 4
	end = span_start + 3 * (span_end - span_start) / 4
endif
start = max (start, file_start)
end = min (end, file_end)

selectObject: wav
formant = To Formant (burg): 0, 5, ceiling_hz, 0.025, 50
frames = Get number of frames
# The formants of each frame in the stretch, numbered after the wide candidates are passed over.
f1# = zero# (0)
f2# = zero# (0)
f3# = zero# (0)
for frame from 1 to frames
	time = Get time from frame number: frame
	if time >= start and time <= end
		candidates = Get number of formants: frame
		numbered = 0
		for candidate from 1 to candidates
			hz = Get value at time: candidate, time, "hertz", "linear"
			bandwidth = Get bandwidth at time: candidate, time, "hertz", "linear"
			wide = max_bandwidth_hz > 0 and bandwidth > max_bandwidth_hz
			if numbered < 3 and hz <> undefined and bandwidth <> undefined and not wide
				numbered += 1
				if numbered = 1
					f1# = combine# (f1#, {hz})
				elsif numbered = 2
					f2# = combine# (f2#, {hz})
				else
					f3# = combine# (f3#, {hz})
				endif
			endif
		endfor
	endif
endfor
@median: f1#
f1 = median.value
@median: f2#
f2 = median.value
@median: f3#
f3 = median.value

selectObject: pitch
f0 = Get mean: start, end, "Hertz"

@text: f1, 1
f1$ = text.s$
@text: f2, 1
f2$ = text.s$
@text: f3, 1
f3$ = text.s$
@text: f0, 2
f0$ = text.s$
writeInfoLine: "F1=", f1$, " F2=", f2$, " F3=", f3$, " F0=", f0$,
... " start=", fixed$ (start, 4), " end=", fixed$ (end, 4)

removeObject: wav, pitch, formant
