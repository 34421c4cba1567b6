//! The sound device: cpal's default output, driven by a [`Renderer`] in its callback.
//!
//! [`Output::open_default`] picks a configuration the device supports and the synthesizer
//! can render: the device's own sample rate when it is one of the engine's
//! ([`SAMPLE_RATES_HZ`]), else 44 100, 48 000, 22 050 or 16 000 Hz, whichever the device takes
//! first; the device's channel count (the mono signal goes to every channel); and 32-bit float
//! or 16-bit integer samples, the device's default format first. A fixed buffer size can be
//! asked for; by default the device chooses. [`Output::start`] moves the renderer into the
//! callback and starts the stream. The error callback only counts: underruns and overruns
//! (cpal's `Xrun`) and other errors, into the renderer's [`Stats`](super::Stats).
//!
//! On Linux cpal goes through ALSA, so `ALSA_CONFIG_PATH` can point the default device
//! elsewhere, for instance at a file (as the tests do).

use super::{OutputSample, Renderer};
use crate::engine::SAMPLE_RATES_HZ;
use crate::error::{Error, Result};
use cpal::traits::{DeviceTrait, HostTrait, StreamTrait};
use std::fmt;
use std::sync::Arc;

/// A device sample format the renderer writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SampleFormat {
    /// 32-bit float in `[-1, 1]`.
    F32,
    /// 16-bit signed integer, converted as the WAV files are.
    I16,
}

impl SampleFormat {
    fn cpal(self) -> cpal::SampleFormat {
        match self {
            SampleFormat::F32 => cpal::SampleFormat::F32,
            SampleFormat::I16 => cpal::SampleFormat::I16,
        }
    }

    fn from_cpal(f: cpal::SampleFormat) -> Option<Self> {
        match f {
            cpal::SampleFormat::F32 => Some(SampleFormat::F32),
            cpal::SampleFormat::I16 => Some(SampleFormat::I16),
            _ => None,
        }
    }

    /// `f32` or `i16`.
    pub fn name(self) -> &'static str {
        match self {
            SampleFormat::F32 => "f32",
            SampleFormat::I16 => "i16",
        }
    }
}

/// What to ask of the device; `None` lets it choose.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Request {
    /// Sample rate, Hz: one of [`SAMPLE_RATES_HZ`].
    pub sample_rate_hz: Option<u32>,
    /// Frames per callback (cpal's `BufferSize::Fixed`).
    pub buffer_frames: Option<u32>,
    /// Channels.
    pub channels: Option<u16>,
    /// Sample format.
    pub format: Option<SampleFormat>,
}

/// The default output device with the configuration chosen for it.
pub struct Output {
    device: cpal::Device,
    config: cpal::StreamConfig,
    format: SampleFormat,
    name: String,
}

impl fmt::Debug for Output {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Output({self})")
    }
}

impl fmt::Display for Output {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {} Hz, {} channel{}, {}, ",
            self.name,
            self.config.sample_rate,
            self.config.channels,
            if self.config.channels == 1 { "" } else { "s" },
            self.format.name()
        )?;
        match self.config.buffer_size {
            cpal::BufferSize::Fixed(n) => write!(f, "{n}-frame buffer"),
            cpal::BufferSize::Default => write!(f, "the device's buffer size"),
        }
    }
}

fn device_error(what: &str, e: impl fmt::Display) -> Error {
    Error::Device(format!(
        "{what}: {e} (is there a sound card or sound server? on Linux, `aplay -L` lists ALSA's \
         devices)"
    ))
}

impl Output {
    /// The host's default output device, configured for `request`.
    pub fn open_default(request: &Request) -> Result<Output> {
        let host = cpal::default_host();
        let device = host
            .default_output_device()
            .ok_or_else(|| device_error("no default output device", "none found"))?;
        let name = device
            .description()
            .map(|d| d.name().to_owned())
            .unwrap_or_else(|_| "the default output device".to_owned());
        let default = device
            .default_output_config()
            .map_err(|e| device_error("the default output device has no configuration", e))?;
        let ranges: Vec<cpal::SupportedStreamConfigRange> = device
            .supported_output_configs()
            .map_err(|e| device_error("the default output device's configurations", e))?
            .collect();
        let channels = request.channels.unwrap_or(default.channels());
        let formats: Vec<SampleFormat> = match request.format {
            Some(f) => vec![f],
            None => match SampleFormat::from_cpal(default.sample_format()) {
                Some(SampleFormat::I16) => vec![SampleFormat::I16, SampleFormat::F32],
                _ => vec![SampleFormat::F32, SampleFormat::I16],
            },
        };
        let mut rates: Vec<u32> = match request.sample_rate_hz {
            Some(r) => vec![r],
            None => {
                let mut r = Vec::new();
                if SAMPLE_RATES_HZ.contains(&default.sample_rate()) {
                    r.push(default.sample_rate());
                }
                r.extend([44_100, 48_000, 22_050, 16_000]);
                r
            }
        };
        rates.dedup();
        if let Some(r) = rates.iter().find(|r| !SAMPLE_RATES_HZ.contains(r)) {
            return Err(Error::Usage(format!(
                "sample rate {r} Hz: use one of 16000, 22050, 44100, 48000"
            )));
        }
        for &rate in &rates {
            for &format in &formats {
                let Some(range) = ranges.iter().find(|c| {
                    c.channels() == channels
                        && c.sample_format() == format.cpal()
                        && (c.min_sample_rate()..=c.max_sample_rate()).contains(&rate)
                }) else {
                    continue;
                };
                let buffer_size = match request.buffer_frames {
                    None => cpal::BufferSize::Default,
                    Some(n) => {
                        if let cpal::SupportedBufferSize::Range { min, max } = range.buffer_size()
                            && !(*min..=*max).contains(&n)
                        {
                            return Err(Error::Usage(format!(
                                "a buffer of {n} frames: {name} takes {min} to {max}"
                            )));
                        }
                        cpal::BufferSize::Fixed(n)
                    }
                };
                return Ok(Output {
                    device,
                    config: cpal::StreamConfig {
                        channels,
                        sample_rate: rate,
                        buffer_size,
                    },
                    format,
                    name,
                });
            }
        }
        let rates: Vec<String> = rates.iter().map(u32::to_string).collect();
        let formats: Vec<&str> = formats.iter().map(|f| f.name()).collect();
        Err(Error::Device(format!(
            "{name} takes none of {} Hz in {} with {channels} channel(s)",
            rates.join(", "),
            formats.join(" or ")
        )))
    }

    /// Sample rate, Hz.
    pub fn sample_rate_hz(&self) -> u32 {
        self.config.sample_rate
    }

    /// Channels.
    pub fn channels(&self) -> u16 {
        self.config.channels
    }

    /// Sample format.
    pub fn format(&self) -> SampleFormat {
        self.format
    }

    /// Frames per callback, when a fixed size was asked for.
    pub fn buffer_frames(&self) -> Option<u32> {
        match self.config.buffer_size {
            cpal::BufferSize::Fixed(n) => Some(n),
            cpal::BufferSize::Default => None,
        }
    }

    /// Moves `renderer` (made at this output's sample rate) into the device's callback and
    /// starts the stream; the stream runs until the returned [`Playing`] is dropped.
    pub fn start(self, renderer: Renderer) -> Result<Playing> {
        if renderer.sample_rate_hz() != self.sample_rate_hz() {
            return Err(Error::Internal(format!(
                "a renderer at {} Hz for a device at {} Hz",
                renderer.sample_rate_hz(),
                self.sample_rate_hz()
            )));
        }
        let stream = match self.format {
            SampleFormat::F32 => build::<f32>(&self.device, &self.config, renderer)?,
            SampleFormat::I16 => build::<i16>(&self.device, &self.config, renderer)?,
        };
        stream
            .play()
            .map_err(|e| device_error("the stream would not start", e))?;
        Ok(Playing {
            _stream: stream,
            output: self,
        })
    }
}

/// The stream in `S` samples, the renderer in its callback.
fn build<S: OutputSample + cpal::SizedSample>(
    device: &cpal::Device,
    config: &cpal::StreamConfig,
    mut renderer: Renderer,
) -> Result<cpal::Stream> {
    let channels = config.channels as usize;
    let stats = Arc::clone(renderer.stats());
    let errors = Arc::clone(&stats);
    device
        .build_output_stream::<S, _, _>(
            *config,
            move |data: &mut [S], info: &cpal::OutputCallbackInfo| {
                let t = info.timestamp();
                let latency = t.playback.duration_since(t.callback);
                stats.set_latency_ns(latency.as_nanos().min(u64::MAX as u128) as u64);
                renderer.render(data, channels);
            },
            move |e: cpal::Error| {
                if e.kind() == cpal::ErrorKind::Xrun {
                    errors.count_xrun();
                } else {
                    errors.count_stream_error();
                }
            },
            None,
        )
        .map_err(|e| device_error("the output stream could not be opened", e))
}

/// A running stream; dropping it stops the device.
pub struct Playing {
    _stream: cpal::Stream,
    output: Output,
}

impl Playing {
    /// The device and its configuration.
    pub fn output(&self) -> &Output {
        &self.output
    }
}
